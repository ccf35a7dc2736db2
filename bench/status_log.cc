#include "bench/status_log.h"

#include <google/protobuf/util/json_util.h>

#include <fstream>
#include <stdexcept>

namespace gp::bench {

std::vector<graphprox::proto::Status> read_status_log(const std::string& path) {
  std::ifstream in(path);
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = true;
  std::vector<graphprox::proto::Status> out;
  for (std::string line; std::getline(in, line);) {
    graphprox::proto::Status row;
    if (google::protobuf::util::JsonStringToMessage(line, &row, options).ok())
      out.push_back(std::move(row));
  }
  if (out.empty()) throw std::runtime_error("no status in " + path);
  return out;
}

}  // namespace gp::bench
