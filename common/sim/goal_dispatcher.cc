#include "sim/goal_dispatcher.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace gp {

GoalDispatcher::GoalDispatcher(std::shared_ptr<const GridMap> map,
                               std::shared_ptr<const LifelongTasks> tasks, int robots)
    : map_(std::move(map)), tasks_(std::move(tasks)), n_(robots) {
  goal_.assign(n_, -1);
  goal_count_.assign(map_->num_nodes(), 0);
  idle_.assign(n_, 0);
  step_.assign(n_, 0);
  task_.assign(n_, -1);
  if (!tasks_) return;
  const auto check = [&](int32_t v) {
    if (v < 0 || v >= map_->num_nodes())
      throw std::invalid_argument("lifelong goals: node " + std::to_string(v) + " is off the map");
  };
  for (const int32_t v : tasks_->goal_cells) check(v);
  for (const auto& seq : tasks_->sequences) {
    for (const int32_t v : seq) check(v);
    if (tasks_->kind == GoalSourceKind::kQueue && seq.empty())
      throw std::invalid_argument("lifelong goals: a queued task has no errands");
  }
  if (tasks_->kind == GoalSourceKind::kGoalCells && tasks_->goal_cells.size() < 2)
    throw std::invalid_argument("lifelong goals: need at least 2 goal cells");
  if (tasks_->kind == GoalSourceKind::kQueue) {
    if (tasks_->open > 0 && tasks_->open < n_) {
      throw std::invalid_argument("lifelong goals: " + std::to_string(tasks_->open) +
                                  " revealed tasks for " + std::to_string(n_) +
                                  " robots; reveal at least one per robot");
    }
    open_.reserve(tasks_->sequences.size());
    first_errand_open_.assign(map_->num_nodes(), 0);
    if (tasks_->assigner == TaskAssigner::kNearest) {
      seen_.assign(map_->num_nodes(), 0);
      queue_.reserve(map_->num_nodes());
    }
  }
}

int32_t GoalDispatcher::set_goal(int robot, int32_t goal) {
  if (goal_[robot] >= 0) --goal_count_[goal_[robot]];
  goal_[robot] = goal;
  ++goal_count_[goal];
  return goal;
}

int32_t GoalDispatcher::go_idle(int robot, int32_t pos) {
  idle_[robot] = 1;
  return set_goal(robot, pos);
}

int32_t GoalDispatcher::draw(const std::vector<int32_t>& nodes, int32_t pos, Rng& rng) const {
  const int component = map_->component_of(pos);
  const auto free_goal = [&](int32_t v) {
    return v != pos && goal_count_[v] == 0 && map_->component_of(v) == component;
  };
  const uint32_t size = static_cast<uint32_t>(nodes.size());
  for (int attempt = 0; attempt < 64; ++attempt) {
    const int32_t v = nodes[rng.below(size)];
    if (free_goal(v)) return v;
  }
  const uint32_t offset = rng.below(size);
  for (uint32_t k = 0; k < size; ++k) {
    const int32_t v = nodes[(offset + k) % size];
    if (free_goal(v)) return v;
  }
  // Every candidate is some robot's goal already: share one.
  for (uint32_t k = 0; k < size; ++k) {
    const int32_t v = nodes[(offset + k) % size];
    if (v != pos && map_->component_of(v) == component) return v;
  }
  return -1;
}

void GoalDispatcher::open_next() {
  if (next_task_ >= tasks_->sequences.size()) return;
  const int32_t k = static_cast<int32_t>(next_task_++);
  open_.push_back(k);
  ++first_errand_open_[tasks_->sequences[static_cast<size_t>(k)].front()];
}

int GoalDispatcher::nearest_open(int32_t pos) {
  if (++stamp_ == 0) {  // wrapped: clear the marks once
    std::fill(seen_.begin(), seen_.end(), 0);
    stamp_ = 1;
  }
  queue_.clear();
  queue_.push_back(pos);
  seen_[pos] = stamp_;
  for (size_t head = 0; head < queue_.size(); ++head) {
    const int32_t v = queue_[head];
    if (first_errand_open_[v] > 0) {
      for (size_t k = 0; k < open_.size(); ++k)
        if (tasks_->sequences[static_cast<size_t>(open_[k])].front() == v)
          return static_cast<int>(k);
    }
    for (int a = 1; a < kNumActions; ++a) {
      const int32_t u = map_->next(v, a);
      if (u >= 0 && seen_[u] != stamp_) {
        seen_[u] = stamp_;
        queue_.push_back(u);
      }
    }
  }
  return 0;  // no open task is reachable: the oldest
}

bool GoalDispatcher::take_task(int robot, int32_t pos) {
  if (open_.empty()) return false;
  const int k = tasks_->assigner == TaskAssigner::kNearest ? nearest_open(pos) : 0;
  const int32_t task = open_[static_cast<size_t>(k)];
  open_.erase(open_.begin() + k);
  const auto& errands = tasks_->sequences[static_cast<size_t>(task)];
  --first_errand_open_[errands.front()];
  task_[robot] = task;
  step_[robot] = 0;
  set_goal(robot, errands.front());
  return true;
}

void GoalDispatcher::reset(const int32_t* pos, int32_t* goals, Rng& rng) {
  tasks_finished_ = 0;
  std::fill(goal_count_.begin(), goal_count_.end(), 0);
  std::fill(goal_.begin(), goal_.end(), -1);
  std::fill(idle_.begin(), idle_.end(), 0);
  std::fill(step_.begin(), step_.end(), 0);
  std::fill(task_.begin(), task_.end(), -1);
  switch (kind()) {
    case GoalSourceKind::kFreeCells:
      for (int i = 0; i < n_; ++i) set_goal(i, goals[i]);
      return;
    case GoalSourceKind::kGoalCells:
      for (int i = 0; i < n_; ++i) {
        const int32_t g = draw(tasks_->goal_cells, pos[i], rng);
        goals[i] = g >= 0 ? set_goal(i, g) : go_idle(i, pos[i]);
      }
      return;
    case GoalSourceKind::kPerRobot:
      for (int i = 0; i < n_; ++i) {
        const bool listed = i < static_cast<int>(tasks_->sequences.size()) &&
                            !tasks_->sequences[static_cast<size_t>(i)].empty();
        goals[i] = listed ? set_goal(i, tasks_->sequences[static_cast<size_t>(i)].front())
                          : go_idle(i, pos[i]);
      }
      return;
    case GoalSourceKind::kQueue: {
      open_.clear();
      std::fill(first_errand_open_.begin(), first_errand_open_.end(), 0);
      next_task_ = 0;
      const size_t total = tasks_->sequences.size();
      const size_t reveal = tasks_->open > 0 ? std::min(total, size_t(tasks_->open)) : total;
      while (next_task_ < reveal) open_next();
      for (int i = 0; i < n_; ++i) goals[i] = take_task(i, pos[i]) ? goal_[i] : go_idle(i, pos[i]);
      return;
    }
  }
}

int32_t GoalDispatcher::next_goal(int robot, int32_t pos, Rng& rng) {
  switch (kind()) {
    case GoalSourceKind::kFreeCells:
    case GoalSourceKind::kGoalCells: {
      ++tasks_finished_;
      const int32_t g = kind() == GoalSourceKind::kGoalCells
                            ? draw(tasks_->goal_cells, pos, rng)
                            : draw(map_->component_nodes(map_->component_of(pos)), pos, rng);
      return g >= 0 ? set_goal(robot, g) : go_idle(robot, pos);
    }
    case GoalSourceKind::kPerRobot: {
      ++tasks_finished_;
      const auto& seq = tasks_->sequences[static_cast<size_t>(robot)];
      const size_t next = static_cast<size_t>(++step_[robot]);
      return next < seq.size() ? set_goal(robot, seq[next]) : go_idle(robot, pos);
    }
    case GoalSourceKind::kQueue: {
      const auto& errands = tasks_->sequences[static_cast<size_t>(task_[robot])];
      const size_t next = static_cast<size_t>(++step_[robot]);
      if (next < errands.size()) return set_goal(robot, errands[next]);
      ++tasks_finished_;
      task_[robot] = -1;
      open_next();
      return take_task(robot, pos) ? goal_[robot] : go_idle(robot, pos);
    }
  }
  return go_idle(robot, pos);
}

}  // namespace gp
