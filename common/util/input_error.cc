#include "util/input_error.h"

namespace gp {
namespace {

std::string format_location(const std::string& file, int line, const std::string& reason) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line);
  return out + ": " + reason;
}

}  // namespace

InputError::InputError(std::string file, int line, const std::string& reason)
    : std::runtime_error(format_location(file, line, reason)),
      file_(std::move(file)),
      line_(line),
      reason_(reason) {}

}  // namespace gp
