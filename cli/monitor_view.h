#pragma once
// What `graphprox monitor` shows: the newest status of a run with what came
// before it (the success history and the step rate), drawn either as a
// dashboard a terminal redraws in place or as one plain line per status.

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "wire.pb.h"

namespace gp::cli {

class MonitorView {
 public:
  void add(const graphprox::proto::Status& status);
  // An actor's heartbeat; the newest of each actor says what it refused.
  void add(const graphprox::proto::Heartbeat& heartbeat);
  bool empty() const { return statuses_ == 0; }

  // Environment steps per second over the last minute of statuses; falls
  // back to the run's average, 0 before any step.
  double env_steps_per_s() const;
  // Seconds to the env-step budget at that rate; negative when unknown (no
  // budget, no rate yet) and 0 once finished.
  double eta_s() const;

  // The dashboard, each line at most `width` columns; `colour` adds ANSI
  // colours. Ends with a newline.
  std::string dashboard(int width, bool colour) const;
  // The plain form: the status line and one line per actor and for the drops.
  std::string lines() const;

 private:
  // What actor `id`'s newest heartbeat says it refused ("reason=n ..."), or "".
  std::string refused_by(uint32_t id) const;

  graphprox::proto::Status last_;
  std::map<uint32_t, graphprox::proto::Heartbeat> heartbeats_;
  std::deque<std::pair<double, uint64_t>> rate_window_;  // (learner wall s, env steps)
  std::deque<double> success_;                           // one per status with episodes
  uint64_t statuses_ = 0;
};

// ▁▂▃▄▅▆▇█ of `values` scaled from lo to hi (clamped), the newest last.
// The policy lag of the run's chunks as shares, "0 62% · 1 30% · stale 8% of
// 500 chunks"; empty before any chunk was trained.
std::string lag_text(const graphprox::proto::Status& s);
std::string sparkline(const std::vector<double>& values, double lo, double hi);
// "[█████▌    ]" with `width` cells between the brackets, eighths for the tip.
std::string progress_bar(double fraction, int width);
// "45s", "12m 05s", "3h 07m", "2d 04h".
std::string format_duration(double seconds);
// 12345678 -> "12,345,678".
std::string with_commas(uint64_t n);
// `line` cut to `width` terminal columns (UTF-8 aware; every code point is one column).
std::string fit_width(const std::string& line, int width);

}  // namespace gp::cli
