#pragma once
// Runs a whole-instance planner (CBS) as a Controller: begin_episode() solves
// the instance from the simulator's current state within the planner's
// limits, act() replays the plan one step at a time. When the planner fails
// (time limit, node budget, no solution) the robots wait in place, so the
// episode counts as the failure it is; timed_out() tells a time limit apart.

#include <memory>

#include "eval/controller.h"
#include "planners/planner.h"

namespace gp {

class PlannerController final : public Controller {
 public:
  PlannerController(std::unique_ptr<Planner> planner, PlannerLimits limits);

  std::string name() const override { return planner_->name(); }
  void begin_episode(const WarehouseSim& sim, uint64_t seed) override;
  void act(const WarehouseSim& sim, uint8_t* actions) override;
  bool timed_out() const override { return result_.timed_out; }

  const PlanResult& last_result() const { return result_; }

 private:
  std::unique_ptr<Planner> planner_;
  PlannerLimits limits_;
  PlanResult result_;
  int start_t_ = 0;
};

}  // namespace gp
