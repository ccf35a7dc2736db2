#include "eval/planner_controller.h"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace gp {

PlannerController::PlannerController(std::unique_ptr<Planner> planner, PlannerLimits limits)
    : planner_(std::move(planner)), limits_(limits) {}

void PlannerController::begin_episode(const WarehouseSim& sim, uint64_t /*seed*/) {
  Task task;
  task.starts.assign(sim.positions(), sim.positions() + sim.num_robots());
  task.goals.assign(sim.goals(), sim.goals() + sim.num_robots());
  PlannerLimits limits = limits_;
  limits.max_steps = std::min(limits.max_steps, sim.config().max_steps - sim.t());
  limits.goal_rule = sim.config().goal_rule;
  result_ = planner_->solve(sim.map_ptr(), task, limits);
  start_t_ = sim.t();
  if (!result_.solved) spdlog::debug("{}: {}", planner_->name(), result_.message);
}

void PlannerController::act(const WarehouseSim& sim, uint8_t* actions) {
  const int n = sim.num_robots();
  if (!result_.solved) {
    std::fill(actions, actions + n, uint8_t{kWait});
    return;
  }
  const int t = sim.t() - start_t_;
  for (int i = 0; i < n; ++i) {
    const int a = action_between(sim.map(), result_.plan.at(i, t), result_.plan.at(i, t + 1));
    actions[i] = static_cast<uint8_t>(a < 0 ? kWait : a);
  }
}

}  // namespace gp
