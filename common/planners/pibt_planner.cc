// PibtPlanner (pibt.h): whole plans from PibtStepper roll-outs, retried with
// other seeds when one stalls.
#include "planners/pibt.h"

#include <algorithm>
#include <chrono>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>

namespace gp {

namespace {

using Clock = std::chrono::steady_clock;

std::string at(const GridMap& map, int node) {
  return "(" + std::to_string(map.x_of(node)) + "," + std::to_string(map.y_of(node)) + ")";
}

}  // namespace

PibtPlanner::PibtPlanner(uint64_t seed, int attempts) : seed_(seed), attempts_(attempts) {
  if (attempts < 1) throw std::invalid_argument("PibtPlanner: attempts must be at least 1");
}

// One roll-out from the task's starts with `seed`; ends when every robot
// arrived, at max_steps, at the deadline, or when no robot arrived for
// `stall_steps` steps.
PibtPlanner::Rollout PibtPlanner::roll_out(PibtStepper& pibt, const Task& task,
                                           const PlannerLimits& limits, uint64_t seed,
                                           const std::function<double()>& seconds) const {
  const int n = task.num_robots();
  const GridMap& map = pibt.map();
  const int stall_steps = std::max(100, 2 * (map.width() + map.height()));
  Rollout r;
  r.plan.paths.assign(n, {});
  std::vector<int32_t> pos = task.starts, next(n);
  std::vector<uint8_t> done(n, 0);
  for (int i = 0; i < n; ++i) {
    r.plan.paths[i].push_back(pos[i]);
    if (pos[i] == task.goals[i]) {
      done[i] = 1;
      ++r.arrived;
    }
  }
  pibt.reset(task.goals.data(), seed);
  int last_arrival = 0;
  while (r.arrived < n) {
    if (r.steps >= limits.max_steps) {
      r.end = "max_steps " + std::to_string(limits.max_steps) + " reached";
      break;
    }
    if (r.steps - last_arrival >= stall_steps) {
      r.end = "no robot arrived in " + std::to_string(stall_steps) + " steps";
      break;
    }
    if (seconds() > limits.time_limit_s) {
      r.timed_out = true;
      r.end = "time limit " + std::to_string(limits.time_limit_s) + " s reached";
      break;
    }
    pibt.step(pos.data(), task.goals.data(), done.data(), next.data());
    ++r.steps;
    for (int i = 0; i < n; ++i) {
      if (done[i]) continue;
      pos[i] = next[i];
      r.plan.paths[i].push_back(pos[i]);
      if (pos[i] == task.goals[i]) {
        done[i] = 1;
        ++r.arrived;
        last_arrival = r.steps;
      }
    }
  }
  return r;
}

PlanResult PibtPlanner::solve(std::shared_ptr<const GridMap> map, const Task& task,
                              const PlannerLimits& limits) {
  const auto begin = Clock::now();
  const std::function<double()> seconds = [&] {
    return std::chrono::duration<double>(Clock::now() - begin).count();
  };
  const GridMap& m = *map;
  check_planner_task(m, task, "PibtPlanner");
  const int n = task.num_robots();
  PlanResult r;
  for (int i = 0; i < n; ++i) {
    if (m.component_of(task.starts[i]) != m.component_of(task.goals[i])) {
      r.plan.paths.assign(n, {});
      for (int k = 0; k < n; ++k) r.plan.paths[k].push_back(task.starts[k]);
      r.message = "robot " + std::to_string(i) + " cannot reach its goal " + at(m, task.goals[i]) +
                  " from " + at(m, task.starts[i]);
      r.solve_s = seconds();
      return r;
    }
  }
  PibtStepper pibt(map, n);
  Rollout best;
  best.arrived = -1;
  int attempt = 0;
  bool time_up = false;
  while (attempt < attempts_) {
    const uint64_t seed = attempt == 0 ? seed_ : derive_seed(seed_, static_cast<uint64_t>(attempt));
    Rollout run = roll_out(pibt, task, limits, seed, seconds);
    ++attempt;
    r.nodes_expanded += run.steps;
    const bool solved = run.arrived == n, timed_out = run.timed_out;
    if (solved || run.arrived > best.arrived) best = std::move(run);
    if (solved) {
      r.message = "solved by roll-out " + std::to_string(attempt) + " in " +
                  std::to_string(best.steps) + " steps; " + std::to_string(pibt.repairs()) +
                  " distance-table repairs around done robots, " + std::to_string(pibt.holds()) +
                  " robot-steps held back from a goal";
      break;
    }
    if (timed_out) {
      time_up = true;
      break;
    }
  }
  r.solved = best.arrived == n;
  r.timed_out = !r.solved && time_up;
  r.nodes_generated = r.nodes_expanded;
  if (!r.solved) {
    r.message = std::to_string(attempt) + " roll-out" + (attempt == 1 ? "" : "s") + " failed (" +
                best.end + " in the best); the best brought " + std::to_string(best.arrived) +
                " of " + std::to_string(n) + " robots to their goals";
  }
  r.plan = std::move(best.plan);
  r.solve_s = seconds();
  return r;
}

}  // namespace gp
