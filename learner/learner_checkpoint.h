#pragma once
// A learner's checkpoint, assembled from its parts: the run id, the training
// loop's state (TrainingLoop::save, with its drops) and the ingest's counts
// (chunks received, dropped by reason), so that a resumed run continues every counter of the
// status. resume_newest() reads one back into the same parts;
// start_from_policy() is the other start, a new run from a policy's weights.

#include <string>

#include "checkpoint.pb.h"
#include "learner/checkpoint_store.h"
#include "learner/chunk_ingest.h"
#include "learner/learner_service.h"
#include "learner/training_loop.h"

namespace gp {

graphprox::proto::Checkpoint assemble_checkpoint(const std::string& run_id, TrainingLoop& loop,
                                                 const ChunkIngest& ingest);

// Continues from the store's newest checkpoint (none: logged, a fresh start).
// Throws InputError naming it when it is another run's or does not fit the
// config's model or trainer.
void resume_newest(const CheckpointStore& store, const std::string& run_id, TrainingLoop& loop,
                   ChunkIngest& ingest);

// Loads the policy file's network weights into `loop`; returns the JSON of
// <run dir>/init_policy.json (run_dir.h). Throws InputError when the file
// does not read or its network is not the config's.
std::string start_from_policy(const std::string& path, TrainingLoop& loop);

// Where a run's training starts: fresh, from --init-policy (returns the JSON
// of init_policy.json, empty otherwise) or from the newest checkpoint
// (--resume). Throws InputError for both options at once, and for a fresh
// start in a run dir that holds an earlier run's checkpoints.
std::string start_training(const LearnerOptions& options, const CheckpointStore& store,
                           const std::string& run_id, TrainingLoop& loop, ChunkIngest& ingest);

}  // namespace gp
