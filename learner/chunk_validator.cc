#include "learner/chunk_validator.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>
#include <utility>

#include "config/run_config.h"
#include "modelspec/model_proto.h"

namespace gp {
namespace {

using graphprox::proto::TrajectoryChunk;

ChunkRejection reject(DropReason reason, std::string detail) {
  return ChunkRejection{reason, std::move(detail)};
}

std::optional<ChunkRejection> check_size(const char* field, size_t got, size_t want) {
  if (got == want) return std::nullopt;
  return reject(DropReason::kSize, std::string(field) + " has " + std::to_string(got) +
                                       " entries, expected " + std::to_string(want));
}

template <typename Ids>
std::optional<ChunkRejection> check_nodes(const char* field, const Ids& ids, int num_nodes) {
  for (int k = 0; k < ids.size(); ++k) {
    if (ids[k] < 0 || ids[k] >= num_nodes) {
      return reject(DropReason::kNode,
                    std::string(field) + "[" + std::to_string(k) + "] = " + std::to_string(ids[k]) +
                        " is not a node of the map (0.." + std::to_string(num_nodes - 1) + ")");
    }
  }
  return std::nullopt;
}

std::optional<ChunkRejection> check_flags(const char* field, const std::string& flags) {
  for (size_t k = 0; k < flags.size(); ++k) {
    if (static_cast<uint8_t>(flags[k]) > 1) {
      return reject(DropReason::kFlag, std::string(field) + "[" + std::to_string(k) +
                                           "] = " + std::to_string(static_cast<uint8_t>(flags[k])) +
                                           " is not 0 or 1");
    }
  }
  return std::nullopt;
}

template <typename Floats>
std::optional<ChunkRejection> check_finite(const char* field, const Floats& values) {
  for (int k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k])) {
      return reject(DropReason::kNonFinite,
                    std::string(field) + "[" + std::to_string(k) + "] is not a finite number");
    }
  }
  return std::nullopt;
}

}  // namespace

ChunkValidator::ChunkValidator(const GridMap& map, uint64_t model_hash, int num_robots,
                               int max_steps)
    : map_hash_(map.fingerprint()),
      model_hash_(model_hash),
      num_nodes_(map.num_nodes()),
      num_robots_(num_robots),
      max_steps_(max_steps) {}

ChunkValidator run_chunk_validator(const RunSetup& setup, FloorCache* floors) {
  ChunkValidator v(*setup.map, model_fingerprint(setup.model), setup.robots,
                   setup.actor.chunk_steps);
  if (setup.floors) v.expect_floors(floors, setup.floors->max_robots);
  if (setup.imitation.enabled()) v.expect_expert_actions();
  if (setup.imitation.expert == Expert::kPp) v.expect_expert_planned();
  if (setup.model.features.priority) v.expect_priorities();
  if (setup.model.features.hold_unsafe_goals) v.expect_held();
  return v;
}

void ChunkValidator::expect_floors(FloorCache* cache, int max_robots) {
  floors_ = cache;
  max_floor_robots_ = max_robots;
}

std::optional<ChunkRejection> ChunkValidator::check_floor(const TrajectoryChunk& c,
                                                          int& num_nodes) const {
  if (!c.has_floor()) {
    return reject(DropReason::kMapHash, "no floor: this run trains on floors the chunks carry");
  }
  std::string error;
  const auto map = floors_->resolve(c.floor(), c.map_hash(), error);
  if (!map) return reject(DropReason::kMapHash, error);
  num_nodes = map->num_nodes();
  const int most = std::min(max_floor_robots_, num_nodes);
  if (c.num_robots() < 1 || c.num_robots() > static_cast<uint32_t>(most)) {
    return reject(DropReason::kRobots, std::to_string(c.num_robots()) + " robots, expected 1.." +
                                           std::to_string(most) + " on this floor");
  }
  return std::nullopt;
}

std::optional<ChunkRejection> ChunkValidator::check(const TrajectoryChunk& c) const {
  int num_nodes = num_nodes_;
  if (floors_) {
    if (auto bad = check_floor(c, num_nodes)) return bad;
  } else if (c.map_hash() != map_hash_) {
    return reject(DropReason::kMapHash, "map fingerprint " + std::to_string(c.map_hash()) +
                                            ", the learner's map has " + std::to_string(map_hash_));
  }
  if (c.model_hash() != model_hash_) {
    return reject(DropReason::kModelHash, "model fingerprint " + std::to_string(c.model_hash()) +
                                              ", the learner's model has " +
                                              std::to_string(model_hash_));
  }
  if (!floors_ && c.num_robots() != static_cast<uint32_t>(num_robots_)) {
    return reject(DropReason::kRobots, std::to_string(c.num_robots()) + " robots, the run has " +
                                           std::to_string(num_robots_));
  }
  if (c.steps() < 1 || c.steps() > static_cast<uint32_t>(max_steps_)) {
    return reject(DropReason::kOversize,
                  std::to_string(c.steps()) + " steps, expected 1.." + std::to_string(max_steps_));
  }
  const size_t n = c.num_robots(), t = c.steps();
  const size_t states = (t + 1) * n, steps = t * n;
  for (auto bad :
       {check_size("positions", c.positions_size(), states),
        check_size("goals", c.goals_size(), states),
        check_size("done", c.done().size(), states),
        check_size("actions", c.actions().size(), steps),
        check_size("log_probs", c.log_probs_size(), steps),
        check_size("values", c.values_size(), steps),
        check_size("rewards", c.rewards_size(), steps),
        check_size("expert_actions", c.expert_actions().size(), expert_actions_ ? steps : 0),
        check_size("expert_planned", c.expert_planned().size(), expert_planned_ ? steps : 0),
        check_flags("expert_planned", c.expert_planned()),
        check_size("priority", c.priority_size(), priorities_ ? states : 0),
        check_size("held", c.held().size(), held_ ? states : 0),
        check_flags("held", c.held()),
        check_finite("priority", c.priority()),
        check_nodes("positions", c.positions(), num_nodes),
        check_nodes("goals", c.goals(), num_nodes),
        check_flags("done", c.done()),
        check_finite("log_probs", c.log_probs()),
        check_finite("values", c.values()),
        check_finite("rewards", c.rewards())}) {
    if (bad) return bad;
  }
  for (const auto& [field, acts, unlabelled] :
       {std::tuple<const char*, const std::string*, bool>{"actions", &c.actions(), false},
        {"expert_actions", &c.expert_actions(), true}}) {
    for (size_t k = 0; k < acts->size(); ++k) {
      const auto a = static_cast<uint8_t>((*acts)[k]);
      if (a >= kNumActions && !(unlabelled && a == kNoLabel)) {
        return reject(
            DropReason::kAction,
            std::string(field) + "[" + std::to_string(k) + "] = " + std::to_string(a) +
                (unlabelled ? " is neither in 0..4 nor 255 (no label)" : " is not in 0..4"));
      }
    }
  }
  for (int k = 0; k < c.log_probs_size(); ++k) {
    if (c.log_probs(k) > 0.0f) {
      return reject(DropReason::kNonFinite, "log_probs[" + std::to_string(k) + "] = " +
                                                std::to_string(c.log_probs(k)) + " is above 0");
    }
  }
  int64_t previous = -1;
  for (int e = 0; e < c.episode_ends_size(); ++e) {
    const auto& end = c.episode_ends(e);
    const std::string where = "episode_ends[" + std::to_string(e) + "]";
    if (end.step() >= t || static_cast<int64_t>(end.step()) <= previous) {
      return reject(DropReason::kEpisodeEnd, where + ".step = " + std::to_string(end.step()) +
                                                 " is out of order or not below steps " +
                                                 std::to_string(t));
    }
    previous = end.step();
    if (end.final_positions_size() != static_cast<int>(n) || end.final_done().size() != n ||
        (end.final_goals_size() != 0 && end.final_goals_size() != static_cast<int>(n)) ||
        end.final_priority_size() != (priorities_ ? static_cast<int>(n) : 0)) {
      return reject(DropReason::kEpisodeEnd,
                    where + ": final state needs " + std::to_string(n) +
                        " positions, done flags, (if any) goals and (if the model reads them) "
                        "priorities");
    }
    if (auto bad = check_finite("final_priority", end.final_priority())) {
      return reject(DropReason::kEpisodeEnd, where + ": " + bad->detail);
    }
    for (auto bad : {check_nodes("final_positions", end.final_positions(), num_nodes),
                     check_nodes("final_goals", end.final_goals(), num_nodes),
                     check_flags("final_done", end.final_done())}) {
      if (bad) return reject(DropReason::kEpisodeEnd, where + ": " + bad->detail);
    }
    if (!std::isfinite(end.metrics().mean_return())) {
      return reject(DropReason::kNonFinite, where + ".metrics.mean_return is not a finite number");
    }
  }
  return std::nullopt;
}

}  // namespace gp
