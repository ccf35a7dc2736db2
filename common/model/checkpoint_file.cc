#include "model/checkpoint_file.h"

#include <limits>
#include <stdexcept>

#include "util/atomic_file.h"
#include "util/input_error.h"

namespace gp {

graphprox::proto::PolicyWeights load_checkpoint_weights(const std::string& path) {
  std::string bytes;
  try {
    bytes = read_file(path);
  } catch (const std::runtime_error& e) {
    throw InputError(path, 0, std::string("cannot read the checkpoint (") + e.what() + ")");
  }
  graphprox::proto::Checkpoint checkpoint;
  if (bytes.size() > static_cast<size_t>(std::numeric_limits<int>::max()) ||
      !checkpoint.ParseFromString(bytes)) {
    throw InputError(path, 0,
                     "neither a policy file nor a learner checkpoint (a Checkpoint message); "
                     "truncated or damaged?");
  }
  if (!checkpoint.has_weights() || checkpoint.weights().tensors_size() == 0) {
    throw InputError(path, 0, "the checkpoint holds no policy weights (not a learner checkpoint?)");
  }
  graphprox::proto::PolicyWeights weights = checkpoint.weights();
  if (weights.version() != checkpoint.policy_version()) {
    throw InputError(path, 0,
                     "the checkpoint's weights are version " + std::to_string(weights.version()) +
                         ", the checkpoint says " + std::to_string(checkpoint.policy_version()));
  }
  return weights;
}

}  // namespace gp
