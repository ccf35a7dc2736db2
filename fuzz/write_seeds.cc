// Writes the seed inputs of fuzz_chunk, fuzz_weights and fuzz_envelope that
// cannot be written by hand (serialised messages, FuzzedDataProvider
// layouts) into DIR/<target>/:
//
//   build-fuzz/bin/write_seeds --write-seeds fuzz/corpus
//
// Deterministic: the same files every run, so the committed seeds only
// change when the messages or the fuzz settings do.

#include <torch/torch.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "features/featuriser.h"
#include "fuzz_setting.h"
#include "model/make_model.h"
#include "model/policy_file.h"
#include "model/policy_weights.h"
#include "wire.pb.h"

namespace {

namespace fs = std::filesystem;
namespace proto = ::graphprox::proto;
using gp::fuzz::kChunkRobots;

// Lays out values the way FuzzedDataProvider consumes them: strings from the
// front (ended by a backslash and another character), integers from the back
// (the most significant byte last in the file).
class ProviderInput {
 public:
  void integer(uint64_t value, uint64_t range) {
    std::vector<uint8_t> bytes;
    for (int shift = 0; shift < 64 && (range >> shift) > 0; shift += 8) {
      bytes.push_back(static_cast<uint8_t>(value >> shift));
    }
    back_.insert(back_.end(), bytes.rbegin(), bytes.rend());
  }
  void boolean(bool b) { integer(b ? 1 : 0, 0xff); }
  void string(const std::string& s) {
    for (char c : s) {
      front_.push_back(c);
      if (c == '\\') front_.push_back(c);
    }
    front_ += "\\E";
  }
  std::string bytes() const { return front_ + std::string(back_.rbegin(), back_.rend()); }

 private:
  std::string front_;
  std::vector<uint8_t> back_;  // in consumption order
};

void write(const fs::path& file, const std::string& bytes) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << bytes;
  std::printf("%s: %zu bytes\n", file.c_str(), bytes.size());
}

// T = kChunkSteps steps of random legal moves from distinct nodes; robots on
// their goal are done. With `episode_end`, an episode ends at step 5.
proto::TrajectoryChunk chunk(const gp::GridMap& map, uint32_t seed, bool episode_end,
                             bool truncated) {
  std::mt19937 rng(seed);
  proto::TrajectoryChunk c;
  c.set_actor_id(1);
  c.set_policy_version(2);
  c.set_map_hash(map.fingerprint());
  c.set_num_robots(kChunkRobots);
  c.set_steps(gp::fuzz::kChunkSteps);
  std::vector<int> pos(kChunkRobots), goal(kChunkRobots);
  for (int i = 0; i < kChunkRobots; ++i) {
    pos[i] = i * 7;
    goal[i] = pos[i] + 2;
  }
  std::vector<bool> done(kChunkRobots, false);
  const auto write_state = [&] {
    for (int i = 0; i < kChunkRobots; ++i) {
      c.add_positions(pos[i]);
      c.add_goals(goal[i]);
      c.mutable_done()->push_back(done[i] ? '\1' : '\0');
    }
  };
  write_state();
  for (int t = 0; t < gp::fuzz::kChunkSteps; ++t) {
    for (int i = 0; i < kChunkRobots; ++i) {
      uint8_t legal[gp::kNumActions];
      const int n = map.legal_actions(pos[i], legal);
      const uint8_t a = done[i] ? 0 : legal[rng() % n];
      c.mutable_actions()->push_back(static_cast<char>(a));
      c.add_log_probs(-1.6f);
      c.add_values(0.1f * static_cast<float>(t));
      c.add_rewards(-0.01f);
      pos[i] = map.next(pos[i], a);
      done[i] = done[i] || pos[i] == goal[i];
    }
    if (episode_end && t == 5) {
      proto::EpisodeEnd* end = c.add_episode_ends();
      end->set_step(static_cast<uint32_t>(t));
      end->set_truncated(truncated);
      for (int i = 0; i < kChunkRobots; ++i) {
        end->add_final_positions(pos[i]);
        end->mutable_final_done()->push_back(done[i] ? '\1' : '\0');
        end->add_final_goals(goal[i]);
      }
      end->mutable_metrics()->set_mean_return(-0.5);
      std::fill(done.begin(), done.end(), false);  // the next episode starts over
    }
    write_state();
  }
  return c;
}

// Three envelopes of one kind: writer 0 with sequences 1, 2, 2 (a duplicate)
// then writer 1 from 5; the payload in each.
std::string envelopes(proto::PayloadKind kind, const std::string& payload) {
  ProviderInput in;
  in.integer(static_cast<uint64_t>(kind) - 1, 4);
  const std::pair<uint64_t, uint64_t> writer_sequence[] = {{0, 1}, {0, 2}, {0, 2}, {1, 5}};
  for (const auto& [writer, sequence] : writer_sequence) {
    in.boolean(true);  // this run's id
    in.string(writer == 0 ? "learner" : "actor-1");
    in.boolean(true);
    in.integer(sequence, 8);
    in.boolean(true);  // the receiver's kind
    in.integer(writer, 3);
    in.string(payload);
  }
  return in.bytes();
}

int write_seeds(const fs::path& dir) {
  const auto map = gp::fuzz::chunk_map();
  const proto::TrajectoryChunk chunks[] = {chunk(*map, 1, false, false), chunk(*map, 2, true, true),
                                           chunk(*map, 3, true, false)};
  for (size_t k = 0; k < std::size(chunks); ++k) {
    write(dir / "chunk" / ("chunk-" + std::to_string(k) + ".pb"), chunks[k].SerializeAsString());
  }
  torch::manual_seed(0);
  std::string graphprox_weights;
  for (const gp::ModelSpec& spec : gp::fuzz::actor_specs()) {
    gp::ActorCritic net = gp::make_model(spec);
    const std::string bytes = gp::to_weights(*net, spec, 3).SerializeAsString();
    if (graphprox_weights.empty()) graphprox_weights = bytes;
    write(dir / "weights" / (std::string(gp::to_string(spec.kind)) + ".pb"), bytes);
  }
  // Policy files of the same tiny networks, with a probe of one scene of two
  // robots on a 6x4 floor, small enough for run.sh's -max_len (one of them
  // records no decoding, as old files).
  {
    std::vector<gp::Cell> cells(24, gp::Cell::kFree);
    cells[8] = cells[9] = gp::Cell::kObstacle;
    gp::Featuriser featuriser(std::make_shared<const gp::GridMap>(6, 4, cells, "seed"));
    const std::vector<int32_t> pos = {0, 9}, goal = {20, 3};
    const std::vector<uint8_t> done = {0, 0};
    const gp::SceneView scene{pos.data(), goal.data(), done.data(), 2};
    gp::FeatureBatch batch;
    featuriser.featurise(&scene, 1, batch);
    bool with_decoding = true;
    for (const gp::ModelSpec& spec : gp::fuzz::actor_specs()) {
      gp::ActorCritic net = gp::make_model(spec);
      const gp::PolicyProbe probe =
          gp::make_probe(*net, gp::wrap_inputs(batch, featuriser.map_tensors()));
      const fs::path file = dir / "policy_file" / (std::string(gp::to_string(spec.kind)) + ".pt");
      fs::create_directories(file.parent_path());
      gp::save_policy_file(
          file.string(), gp::to_weights(*net, spec, 3), probe,
          with_decoding ? std::optional<gp::PolicyDecoding>(gp::PolicyDecoding{}) : std::nullopt);
      std::printf("%s: %ju bytes\n", file.c_str(), static_cast<uintmax_t>(fs::file_size(file)));
      with_decoding = false;
    }
  }
  proto::Status status;
  status.set_run_id(gp::fuzz::kRunId);
  status.set_policy_version(4);
  (*status.mutable_dropped())["stale"] = 2;
  status.set_phase("training");
  proto::Heartbeat heartbeat;
  heartbeat.set_actor_id(1);
  heartbeat.set_host("localhost");
  heartbeat.set_state("running");
  proto::Control control;
  control.set_command(proto::Control::COMMAND_STOP);
  control.set_reason("budget reached");
  const fs::path env = dir / "envelope";
  write(env / "trajectory.bin",
        envelopes(proto::PAYLOAD_TRAJECTORY, chunks[1].SerializeAsString()));
  write(env / "weights.bin", envelopes(proto::PAYLOAD_WEIGHTS, graphprox_weights));
  write(env / "status.bin", envelopes(proto::PAYLOAD_STATUS, status.SerializeAsString()));
  write(env / "heartbeat.bin", envelopes(proto::PAYLOAD_HEARTBEAT, heartbeat.SerializeAsString()));
  write(env / "control.bin", envelopes(proto::PAYLOAD_CONTROL, control.SerializeAsString()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3 || std::string(argv[1]) != "--write-seeds") {
    std::fprintf(stderr, "usage: %s --write-seeds DIR\n", argv[0]);
    return 2;
  }
  return write_seeds(argv[2]);
}
