#pragma once
// What of a PpoTrainer a checkpoint holds besides the network weights: the
// Adam state, the value normaliser's statistics, the env steps trained, and
// both random generators (the trainer's minibatch shuffle and LibTorch's
// default CPU generator), so a resumed run continues exactly as the
// interrupted one would have from that checkpoint.

#include "checkpoint.pb.h"
#include "learner/ppo_trainer.h"

namespace gp {

void save_trainer_state(PpoTrainer& trainer, graphprox::proto::Checkpoint& out);

// Throws std::runtime_error when the saved state does not fit the trainer
// (another optimiser, a generator state of the wrong size). A checkpoint
// without generator states (written before they were saved) leaves the
// generators as they are.
void restore_trainer_state(const graphprox::proto::Checkpoint& checkpoint, PpoTrainer& trainer);

}  // namespace gp
