#include "warehouse/tasks.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace gp {
namespace {

// Moves a uniform choice from pool[i..] to pool[i] (one Fisher-Yates step).
void draw_into(std::vector<int32_t>& pool, int i, Rng& rng) {
  const int j = i + static_cast<int>(rng.below(static_cast<uint32_t>(pool.size() - i)));
  std::swap(pool[i], pool[j]);
}

}  // namespace

SeededTaskSource::SeededTaskSource(std::shared_ptr<const GridMap> map, int robots, uint64_t seed)
    : map_(std::move(map)), robots_(robots), seed_(seed) {
  if (robots_ < 1)
    throw std::invalid_argument("need at least 1 robot, got " + std::to_string(robots_));
}

RandomTaskSource::RandomTaskSource(std::shared_ptr<const GridMap> map, int robots, uint64_t seed)
    : SeededTaskSource(std::move(map), robots, seed) {
  const int free = map_->largest_component() < 0
                       ? 0
                       : static_cast<int>(map_->component_nodes(map_->largest_component()).size());
  if (free < std::max(2, robots_)) {
    throw std::invalid_argument(
        std::to_string(robots_) + " robots need " + std::to_string(std::max(2, robots_)) +
        " free cells in one connected component; the largest has " + std::to_string(free));
  }
  pool_ = map_->component_nodes(map_->largest_component());
}

void RandomTaskSource::make(uint64_t episode, Task& out) {
  Rng rng(derive_seed(seed_, episode));
  // The component list is restored to one fixed order first, so the draw
  // depends only on (seed, episode), not on earlier calls.
  const auto& component = map_->component_nodes(map_->largest_component());
  std::copy(component.begin(), component.end(), pool_.begin());
  out.starts.resize(robots_);
  out.goals.resize(robots_);
  for (int i = 0; i < robots_; ++i) {
    draw_into(pool_, i, rng);
    out.starts[i] = pool_[i];
  }
  std::copy(component.begin(), component.end(), pool_.begin());
  const int n = static_cast<int>(pool_.size());
  for (int i = 0; i < robots_; ++i) {
    draw_into(pool_, i, rng);
    if (pool_[i] == out.starts[i]) {
      // Swap in any other remaining candidate (there is one: n >= 2 and
      // the one later rows would still take).
      if (i + 1 < n) {
        const int j = i + 1 + static_cast<int>(rng.below(static_cast<uint32_t>(n - i - 1)));
        std::swap(pool_[i], pool_[j]);
      } else {
        // Last cell left: trade goals with an earlier robot instead.
        const int k = static_cast<int>(rng.below(static_cast<uint32_t>(i)));
        std::swap(out.goals[k], pool_[i]);
      }
    }
    out.goals[i] = pool_[i];
  }
}

std::string RandomTaskSource::describe() const {
  return "random tasks, " + std::to_string(robots_) + " robots, seed " + std::to_string(seed_);
}

std::unique_ptr<TaskSource> RandomTaskSource::clone() const {
  return std::make_unique<RandomTaskSource>(map_, robots_, seed_);
}

ScenarioTaskSource::ScenarioTaskSource(std::shared_ptr<const GridMap> map, Scenario scen,
                                       int robots, uint64_t seed)
    : SeededTaskSource(std::move(map), robots, seed), scen_(std::move(scen)) {
  validate_scenario(scen_, *map_);
  const int rows = static_cast<int>(scen_.entries.size());
  if (robots_ > rows) {
    throw std::invalid_argument(std::to_string(robots_) + " robots but " + scen_.path +
                                " has only " + std::to_string(rows) + " rows");
  }
  for (const ScenarioEntry& e : scen_.entries) {
    starts_.push_back(map_->node_at(e.start_x, e.start_y));
    goals_.push_back(map_->node_at(e.goal_x, e.goal_y));
  }
  rows_.resize(rows);
}

void ScenarioTaskSource::make(uint64_t episode, Task& out) {
  std::iota(rows_.begin(), rows_.end(), 0);
  if (episode > 0) {
    Rng rng(derive_seed(seed_, episode));
    for (int i = 0; i < robots_; ++i) draw_into(rows_, i, rng);
  }
  out.starts.resize(robots_);
  out.goals.resize(robots_);
  for (int i = 0; i < robots_; ++i) {
    out.starts[i] = starts_[rows_[i]];
    out.goals[i] = goals_[rows_[i]];
  }
}

std::string ScenarioTaskSource::describe() const {
  return "scenario " + scen_.path + ", " + std::to_string(robots_) + " robots, seed " +
         std::to_string(seed_);
}

std::unique_ptr<TaskSource> ScenarioTaskSource::clone() const {
  return std::make_unique<ScenarioTaskSource>(map_, scen_, robots_, seed_);
}

FixedStartsTaskSource::FixedStartsTaskSource(std::vector<int32_t> starts, std::string origin)
    : starts_(std::move(starts)), origin_(std::move(origin)) {
  if (starts_.empty()) throw std::invalid_argument("need at least 1 robot, got 0");
}

void FixedStartsTaskSource::make(uint64_t, Task& out) {
  out.starts = starts_;
  out.goals = starts_;
}

std::string FixedStartsTaskSource::describe() const { return "starts from " + origin_; }

std::unique_ptr<TaskSource> FixedStartsTaskSource::clone() const {
  return std::make_unique<FixedStartsTaskSource>(*this);
}

}  // namespace gp
