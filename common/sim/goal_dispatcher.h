#pragma once
// Hands out lifelong goals (warehouse/lifelong_tasks.h) during an episode:
// the simulator asks it for a robot's first goal at reset and for the next one
// each time the robot reaches its goal.
//
//  * Free cells and goal cells: a uniform draw that avoids the robot's own
//    cell and, while any is left, every cell that is some robot's goal.
//  * Per-robot sequences: the next listed goal; a robot past its last one
//    idles where it stands.
//  * Task queue: a robot that finished its task (or has none) takes an open
//    task by the assigner's rule, the next task of the file opens in its
//    place, and the robot visits the task's errands in order. With no open
//    task left the robot idles.
// An idle robot's goal is the cell it stood on when it went idle; it earns
// nothing and is never counted as arriving again.
//
// Draws use the simulator's generator, so episodes are reproducible from
// the simulator's seed. Allocates only in its constructor and reset().

#include <cstdint>
#include <memory>
#include <vector>

#include "util/rng.h"
#include "warehouse/grid_map.h"
#include "warehouse/lifelong_tasks.h"

namespace gp {

class GoalDispatcher {
 public:
  // `tasks` null means uniform free cells. Throws std::invalid_argument when
  // a node of `tasks` is off the map.
  GoalDispatcher(std::shared_ptr<const GridMap> map, std::shared_ptr<const LifelongTasks> tasks,
                 int robots);

  // Whether reset() replaces the task's goals (every source but free cells,
  // which keeps the task source's first goals).
  bool chooses_first_goals() const { return kind() != GoalSourceKind::kFreeCells; }

  // Starts an episode with robots on `pos`: records `goals` (free cells) or
  // writes each robot's first goal into it, in robot order.
  void reset(const int32_t* pos, int32_t* goals, Rng& rng);

  // `robot` stands on its goal at `pos`: returns its next goal (`pos` when it
  // goes idle).
  int32_t next_goal(int robot, int32_t pos, Rng& rng);

  bool idle(int robot) const { return idle_[robot] != 0; }
  // Tasks finished this episode: every goal reached, except that a queued
  // task of several errands counts once, at its last.
  int64_t tasks_finished() const { return tasks_finished_; }

 private:
  GoalSourceKind kind() const { return tasks_ ? tasks_->kind : GoalSourceKind::kFreeCells; }
  int32_t draw(const std::vector<int32_t>& nodes, int32_t pos, Rng& rng) const;
  int32_t set_goal(int robot, int32_t goal);
  int32_t go_idle(int robot, int32_t pos);
  // Queue: gives `robot` an open task; false when none is open.
  bool take_task(int robot, int32_t pos);
  void open_next();
  int nearest_open(int32_t pos);

  std::shared_ptr<const GridMap> map_;
  std::shared_ptr<const LifelongTasks> tasks_;
  int n_;
  int64_t tasks_finished_ = 0;
  std::vector<int32_t> goal_;        // per robot: its current goal, -1 before reset
  std::vector<int32_t> goal_count_;  // per node: robots whose goal it is
  std::vector<uint8_t> idle_;
  std::vector<int32_t> step_;  // per robot: index of its goal in its sequence or task
  std::vector<int32_t> task_;  // queue: the robot's task, -1 if none
  // Queue: open tasks in the order they opened, the next task of the file to
  // open, and per node the open tasks whose first errand it is.
  std::vector<int32_t> open_;
  size_t next_task_ = 0;
  std::vector<int32_t> first_errand_open_;
  // Nearest assigner: BFS scratch.
  std::vector<uint32_t> seen_;
  uint32_t stamp_ = 0;
  std::vector<int32_t> queue_;
};

}  // namespace gp
