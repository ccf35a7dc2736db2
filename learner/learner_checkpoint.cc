#include "learner/learner_checkpoint.h"

#include <spdlog/spdlog.h>

#include "learner/run_dir.h"
#include "model/policy_file.h"
#include "model/policy_weights.h"
#include "util/input_error.h"

namespace gp {

graphprox::proto::Checkpoint assemble_checkpoint(const std::string& run_id, TrainingLoop& loop,
                                                 const ChunkIngest& ingest) {
  graphprox::proto::Checkpoint c;
  c.set_run_id(run_id);
  loop.save(c);
  c.set_chunks_received(ingest.received());
  for (const auto& [k, v] : ingest.dropped()) (*c.mutable_dropped())[k] += v;
  return c;
}

void resume_newest(const CheckpointStore& store, const std::string& run_id, TrainingLoop& loop,
                   ChunkIngest& ingest) {
  const auto newest = store.newest();
  if (!newest) {
    spdlog::info("--resume: no checkpoint in {}, starting fresh", store.dir());
    return;
  }
  const auto& [path, c] = *newest;
  if (c.run_id() != run_id)
    throw InputError(path, 0,
                     "checkpoint of run '" + c.run_id() + "', config says '" + run_id + "'");
  try {
    loop.restore(c);
  } catch (const WeightsError& e) {
    throw InputError(path, 0, std::string("does not fit the config's model: ") + e.what());
  } catch (const std::runtime_error& e) {
    throw InputError(path, 0, std::string("does not fit the config's trainer: ") + e.what());
  }
  ingest.restore(c.chunks_received(), {c.dropped().begin(), c.dropped().end()});
  spdlog::info("resumed from {}: version {}, {} env steps", path, loop.version(), c.env_steps());
}

std::string start_from_policy(const std::string& path, TrainingLoop& loop) {
  const PolicyFile file = load_policy_file(path);
  try {
    loop.start_from(file.weights);
  } catch (const WeightsError& e) {
    throw InputError(path, 0, std::string("does not fit the config's network: ") + e.what());
  }
  std::string json = describe_init_policy(path, file.weights.version());
  spdlog::info("initial weights from {} (version {})", path, file.weights.version());
  return json;
}

std::string start_training(const LearnerOptions& o, const CheckpointStore& store,
                           const std::string& run_id, TrainingLoop& loop, ChunkIngest& ingest) {
  std::string init_policy_json;
  if (!o.init_policy.empty()) {
    if (o.resume) {
      throw InputError("--init-policy", 0,
                       "starts a new run and --resume continues one; give one of them");
    }
    init_policy_json = start_from_policy(o.init_policy, loop);
  }
  if (o.resume) {
    resume_newest(store, run_id, loop, ingest);
  } else if (!store.list().empty()) {
    // A fresh run would interleave its checkpoints with the old run's.
    throw InputError(o.run_dir, 0,
                     "holds checkpoints of an earlier run; pass --resume to continue it, or "
                     "choose another --run-dir");
  }
  return init_policy_json;
}

}  // namespace gp
