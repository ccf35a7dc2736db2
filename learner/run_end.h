#pragma once
// How a learner's run ends. end_reason() says why it should end now: an
// older learner holds the run (this one yields), SIGINT/SIGTERM, the
// env-step budget, the target success over at least min_episodes episodes,
// or the wall-time limit. stop_actors() is the last word to the actors: a
// STOP with that reason, the final status, then up to 2 s for both to be
// acknowledged, so that actors exit 0 rather than waiting for a silent learner.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "transport/writer.h"
#include "wire.pb.h"

namespace gp {

struct EndLimits {
  uint64_t env_step_budget = 0;  // 0 = none
  double target_success = 0.0;   // rolling success %, 0 = none
  uint64_t min_episodes = 20;    // episodes in the window before the target counts
  double max_wall_s = 0.0;       // 0 = none
};

struct RunProgress {
  std::optional<graphprox::proto::LearnerIdentity> displaced_by;
  uint64_t env_steps = 0;
  size_t window_episodes = 0;  // episodes in the rolling window
  double success_rate = 0.0;   // over the window, percent
  double seconds = 0.0;        // since this process started
};

std::optional<std::string> end_reason(const EndLimits& limits, const RunProgress& progress);

// `publish_final_status` sends the finished status (after STOP, before the wait).
void stop_actors(transport::ControlWriter& control, const transport::StatusWriter& status,
                 const std::string& why, const std::function<void()>& publish_final_status);

}  // namespace gp
