#include "learner/run_end.h"

#include "learner/rival_learners.h"
#include "transport/stop_signals.h"

namespace gp {

std::optional<std::string> end_reason(const EndLimits& limits, const RunProgress& p) {
  if (p.displaced_by)
    return "another, older learner trains this run (" + describe(*p.displaced_by) + ")";
  if (transport::stop_requested()) return "signal " + std::to_string(transport::stop_signal());
  if (limits.env_step_budget && p.env_steps >= limits.env_step_budget)
    return "env-step budget reached";
  if (limits.target_success > 0 && p.window_episodes >= limits.min_episodes &&
      p.success_rate >= limits.target_success)
    return "target success reached";
  if (limits.max_wall_s > 0 && p.seconds >= limits.max_wall_s) return "wall-time limit reached";
  return std::nullopt;
}

void stop_actors(transport::ControlWriter& control, const transport::StatusWriter& status,
                 const std::string& why, const std::function<void()>& publish_final_status) {
  graphprox::proto::Control stop;
  stop.set_command(graphprox::proto::Control::COMMAND_STOP);
  stop.set_reason(why);
  control.write(stop);
  publish_final_status();
  control.wait_for_acks(2.0);
  status.wait_for_acks(2.0);
}

}  // namespace gp
