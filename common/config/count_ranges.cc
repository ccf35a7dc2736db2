#include "config/count_ranges.h"

#include <map>

#include "transport_settings/transport_settings.h"

namespace gp {
namespace {

constexpr uint64_t kMaxPayloadBytes = 1ull << 30;  // one sample must fit Cyclone's 32-bit sizes

const std::map<std::string, CountRange>& ranges() {
  static const std::map<std::string, CountRange> kRanges = {
      {"robots", {1, 0, true}},
      {"map.warehouse.width", {8, 4096}},
      {"map.warehouse.height", {8, 4096}},
      {"map.warehouse.aisle_width", {1, 64}},
      {"map.warehouse.cross_aisle_width", {1, 64}},
      {"map.warehouse.shelf_depth", {1, 64}},
      {"map.warehouse.shelf_length", {1, 1024}},
      {"map.warehouse.border_width", {1, 64}},
      {"map.warehouse.station_spacing", {1, 4096}},
      {"map.warehouse.pillars", {0, 1u << 20}},
      {"map.floor.width", {8, 256}},
      {"map.floor.height", {8, 256}},
      {"sim.max_steps", {1, 1000000}},
      {"sim.lifelong.reveal", {1, 100000000}},
      {"eval.episodes", {1, 1000000}},
      {"planners.max_nodes", {1, 1000000000}},
      // Checked by modelspec/model_proto.cc; run_config_test checks that the two agree.
      {"model.graphprox.layers", {0, 64}},
      {"model.graphprox.width", {1, 4096}},
      {"model.graphprox.actor_radius", {0, 32}},
      {"model.graphprox.hidden", {1, 4096}},
      {"model.graphprox.intent_rounds", {0, 4}},
      {"model.mappo_cnn.window_radius", {1, 32}},
      {"model.mappo_cnn.channels", {1, 1024}},
      {"model.mappo_cnn.conv_layers", {1, 16}},
      {"model.mappo_cnn.critic_conv_layers", {1, 16}},
      {"model.mappo_cnn.hidden", {1, 4096}},
      {"model.features.max_distance", {0, 1u << 30}},
      {"model.features.hold_patience", {0, 1u << 20}},
      {"model.features.hold_protected_stall", {0, 1u << 20}},
      {"ppo.epochs", {1, 1000}},
      {"ppo.minibatches", {1, 4096}},
      {"ppo.batch_chunks", {1, 1000000}},
      {"ppo.max_policy_lag", {0, 1000000}},
      {"actor.envs", {1, 4096}},
      {"actor.chunk_steps", {1, 100000}},
      {"actor.collects_per_version", {1, 1000}},
      {"floors.min_size", {8, 256}},
      {"floors.max_size", {8, 256}},
      {"floors.max_robots", {1, 65536}},
      {"floors.curriculum.window", {1, 100000}},
      {"transport.domain_id", {0, transport::TransportSettings::kMaxDomainId}},
      {"transport.trajectory_queue", {1, 65536}},
      {"transport.heartbeat_queue", {1, 65536}},
      {"transport.max_chunk_bytes", {64, kMaxPayloadBytes, false, " bytes"}},
      {"transport.max_weights_bytes", {64, kMaxPayloadBytes, false, " bytes"}},
      {"transport.max_message_bytes", {64, kMaxPayloadBytes, false, " bytes"}},
  };
  return kRanges;
}

}  // namespace

std::string CountRange::describe() const {
  if (open_hi) return "must be at least " + std::to_string(lo) + unit;
  return "must be in " + std::to_string(lo) + ".." + std::to_string(hi) + unit;
}

std::optional<CountRange> count_range(const std::string& path) {
  const auto it = ranges().find(path);
  if (it == ranges().end()) return std::nullopt;
  return it->second;
}

}  // namespace gp
