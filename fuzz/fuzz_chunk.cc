// Trajectory chunks off the wire: bytes -> TrajectoryChunk -> ChunkIngest
// (ChunkValidator, version check, queue), then what the learner does next
// with an accepted chunk, short of LibTorch: RolloutBatch::add, the
// featuriser on every scene (default features and all options on), GAE and
// the value normaliser over the batch.

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "features/featuriser.h"
#include "fuzz_setting.h"
#include "learner/chunk_ingest.h"
#include "learner/gae.h"
#include "learner/ingest_queue.h"
#include "learner/rollout_batch.h"
#include "learner/value_norm.h"
#include "wire.pb.h"

namespace {

using gp::fuzz::kChunkRobots;
// The learner's model fingerprint here. A chunk without one (0) is given it,
// so inputs reach past that check; any other value tests the refusal.
constexpr uint64_t kModelHash = 0x6a09e667f3bcc909ull;

struct Learner {
  std::shared_ptr<const gp::GridMap> map = gp::fuzz::chunk_map();
  gp::IngestQueue queue{4};
  gp::ChunkIngest ingest{*map, kModelHash, kChunkRobots, gp::fuzz::kChunkSteps, queue};
  gp::Featuriser plain{map};
  gp::Featuriser all_options{map, gp::FeatureSpec{true, 0, true}};
  gp::FeatureBatch features;
  Learner() { ingest.set_newest_version(1u << 20); }
};

void featurise_all(gp::Featuriser& featuriser, const gp::RolloutBatch& batch,
                   gp::FeatureBatch& out) {
  std::vector<gp::SceneView> scenes;
  for (int s = 0; s < batch.num_scenes(); ++s) scenes.push_back(batch.scene(s));
  featuriser.featurise(scenes.data(), static_cast<int>(scenes.size()), out);
}

void advantages(const gp::RolloutBatch& b) {
  const size_t jn = static_cast<size_t>(b.num_transitions()) * kChunkRobots;
  // The behaviour values stand in for the critic's.
  std::vector<float> next_values(jn), adv(jn), returns(jn);
  for (int j = 0; j < b.num_transitions(); ++j) {
    for (int i = 0; i < kChunkRobots; ++i) {
      next_values[j * kChunkRobots + i] = b.behaviour_values[j * kChunkRobots + i] * 0.5f;
    }
  }
  gp::GaeInputs in;
  in.transitions = b.num_transitions();
  in.robots = kChunkRobots;
  in.rewards = b.rewards.data();
  in.values = b.behaviour_values.data();
  in.next_values = next_values.data();
  in.active = b.active.data();
  in.terminal = b.terminal.data();
  in.breaks = b.breaks.data();
  gp::compute_gae(in, 0.99f, 0.95f, adv.data(), returns.data());
  gp::ValueNorm norm;
  norm.update(returns.data(), b.active.data(), jn);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gp::fuzz::silence_protobuf_logs();
  static Learner learner;
  graphprox::proto::TrajectoryChunk chunk;
  if (!chunk.ParseFromArray(data, static_cast<int>(size))) return 0;
  if (chunk.model_hash() == 0) chunk.set_model_hash(kModelHash);
  learner.ingest.offer(std::move(chunk));
  const auto accepted = learner.queue.pop(1, std::chrono::milliseconds(0));
  if (accepted.empty()) return 0;
  gp::RolloutBatch batch(kChunkRobots);
  batch.add(accepted.front());
  if (batch.num_transitions() != static_cast<int>(accepted.front().steps())) std::abort();
  featurise_all(learner.plain, batch, learner.features);
  featurise_all(learner.all_options, batch, learner.features);
  advantages(batch);
  return 0;
}
