// The sim section: episode length, lifelong goals, the goal rule and the
// reward weights.
#include "config/sections.h"

#include <cmath>
#include <string>

#include "config/field_checks.h"

namespace gp {
namespace {

float checked_weight(const FieldLocator& loc, const std::string& field, double v) {
  if (!std::isfinite(v) || std::abs(v) > 1e6) {
    loc.fail(field, "must be a finite number of magnitude at most 1e6, got " + std::to_string(v));
  }
  return static_cast<float>(v);
}

void load_reward(const proto::RewardWeights& r, RewardWeights& out, const FieldLocator& loc) {
  if (r.has_step()) out.step = checked_weight(loc, "sim.reward.step", r.step());
  if (r.has_goal()) out.goal = checked_weight(loc, "sim.reward.goal", r.goal());
  if (r.has_collision()) out.collision = checked_weight(loc, "sim.reward.collision", r.collision());
  if (r.has_progress()) out.progress = checked_weight(loc, "sim.reward.progress", r.progress());
  if (r.has_progress_around_parked()) out.progress_around_parked = r.progress_around_parked();
}

}  // namespace

void load_sim_section(RunSetup& s, const FieldLocator& loc) {
  const proto::SimulatorConfig& sim = s.config.sim();
  if (sim.has_max_steps()) s.sim.max_steps = checked_uint(loc, "sim.max_steps", sim.max_steps());
  if (sim.has_lifelong_goals()) s.sim.lifelong_goals = sim.lifelong_goals();
  if (sim.has_goal_rule()) {
    s.sim_goal_rule_line = loc.line("sim.goal_rule");
    if (sim.goal_rule() == "stay") {
      s.sim.goal_rule = GoalRule::kStay;
    } else if (sim.goal_rule() == "standard") {
      s.sim.goal_rule = GoalRule::kStandard;
    } else {
      loc.fail("sim.goal_rule",
               "must be \"stay\" or \"standard\", got \"" + sim.goal_rule() + "\"");
    }
    if (s.sim.goal_rule == GoalRule::kStandard && s.sim.lifelong_goals)
      loc.fail("sim.goal_rule",
               "\"standard\" is a rule for one-shot episodes; lifelong goals never finish");
  }
  load_reward(sim.reward(), s.sim.reward, loc);
}

}  // namespace gp
