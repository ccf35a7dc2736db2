#include "model/policy_source.h"

#include <fstream>

#include "model/checkpoint_file.h"
#include "util/input_error.h"

namespace gp {
namespace {

// Policy files are zip archives (torch::pickle_save): "PK\3\4".
bool looks_like_zip(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  in.read(magic, sizeof magic);
  return in.gcount() == 4 && magic[0] == 'P' && magic[1] == 'K' && magic[2] == 3 && magic[3] == 4;
}

}  // namespace

PolicySource load_policy_source(const std::string& path) {
  PolicySource out;
  if (looks_like_zip(path) || !std::ifstream(path).good()) {
    PolicyFile file = load_policy_file(path);  // also names a missing file
    out.weights = std::move(file.weights);
    out.model = std::move(file.model);
    out.decoding = file.decoding;
    return out;
  }
  out.weights = load_checkpoint_weights(path);
  out.checkpoint = true;
  try {
    out.model = model_from_weights(out.weights);
  } catch (const WeightsError& e) {
    throw InputError(path, 0, std::string("the checkpoint's weights: ") + e.what());
  }
  out.model.net->eval();
  return out;
}

}  // namespace gp
