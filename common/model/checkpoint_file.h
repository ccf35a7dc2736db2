#pragma once
// Reading a learner checkpoint (<run dir>/checkpoints/checkpoint-<version>.pb,
// a serialised Checkpoint message, proto/checkpoint.proto) outside the
// learner: eval and export take the network weights inside it. Here in
// common/, so the command line need not depend on learner/ (which writes
// them, learner/checkpoint_store.h).

#include <string>

#include "checkpoint.pb.h"
#include "wire.pb.h"

namespace gp {

// The checkpoint's policy weights, with its policy version. Throws InputError
// naming the path when the file cannot be read, is not a Checkpoint message
// (a truncated or damaged file) or holds no weights.
graphprox::proto::PolicyWeights load_checkpoint_weights(const std::string& path);

}  // namespace gp
