// graphprox monitor: the learner's status (and the actors' heartbeats) as
// they arrive on DDS. On a terminal a dashboard redrawn in place (progress to
// the budget, ETA, success sparkline, actors); otherwise, or with --plain, one
// line per status. --once --json prints one status as JSON and exits.

#include <sys/ioctl.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cli/commands.h"
#include "cli/monitor_view.h"
#include "config/run_config.h"
#include "transport/dds_node.h"
#include "transport/stop_signals.h"
#include "util/clock.h"
#include "util/input_error.h"
#include "util/json_reader.h"
#include "util/logging.h"
#include "util/proto_json.h"

namespace gp::cli {
namespace {

namespace fs = std::filesystem;

constexpr double kSilenceNoteS = 5.0;  // first note about a silent run, then 4x further apart

struct MonitorArgs {
  std::string config, run_id = "graphprox", run_dir, partition;
  bool once = false, json = false, plain = false;
  double timeout_s = 30.0;
};

int terminal_width() {
  winsize ws{};
  if (ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
  return 100;
}

// Draws the dashboard over the previous one: the cursor goes back up the
// lines drawn last time and everything below is cleared first.
class Redrawer {
 public:
  void draw(const std::string& text) {
    if (lines_ > 0) std::printf("\x1b[%dA\r\x1b[J", lines_);
    std::fputs(text.c_str(), stdout);
    std::fflush(stdout);
    lines_ = 0;
    for (char c : text) lines_ += c == '\n';
  }

 private:
  int lines_ = 0;
};

// Waits for <run dir>/dds.json (the learner writes it once it holds the
// run) and takes the run id, domain and partition from it. False when a
// signal came first.
bool locate_run(const fs::path& run_dir, std::string& run_id,
                transport::TransportSettings& settings) {
  const fs::path file = run_dir / "dds.json";
  const auto start = std::chrono::steady_clock::now();
  double noted = 0.0;
  while (!fs::exists(file)) {
    if (transport::stop_requested()) return false;
    const double waited = seconds_since(start);
    if (waited >= noted) {
      std::cerr << "waiting for " << file.string()
                << " (the learner writes it when it starts) ...\n";
      noted = waited + 30.0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  const Json dds = read_json_file(file.string());
  try {
    run_id = dds["run_id"].string;
    settings.domain_id = static_cast<uint32_t>(dds["domain_id"].number);
    settings.partition = dds["partition"].string;
  } catch (const JsonError& e) {
    throw InputError(file.string(), 0, e.what());
  }
  return true;
}

int run_monitor(const MonitorArgs& a, const CLI::App& cmd) {
  transport::TransportSettings settings;
  std::string run_id = a.run_id;
  if (!a.config.empty()) {
    const RunSetup setup = load_run_config(a.config);
    settings = setup.transport;
    if (!cmd.count("--run-id")) run_id = setup.run_id;
  }
  transport::apply_environment_overrides(settings);
  transport::install_stop_signals();
  if (!a.run_dir.empty() && !locate_run(a.run_dir, run_id, settings)) return 0;
  if (!a.partition.empty()) settings.partition = a.partition;
  const bool live = !a.json && !a.plain && isatty(STDOUT_FILENO);
  const bool colour = live && !no_color();
  // --once always gives up (after 30 s by default); a dashboard only when told.
  const bool give_up = a.once || cmd.count("--timeout") > 0;
  transport::DdsNode node(run_id, "monitor", settings);
  transport::StatusReader status = node.reader<graphprox::proto::Status>();
  transport::HeartbeatReader beats = node.reader<graphprox::proto::Heartbeat>();
  MonitorView view;
  Redrawer screen;
  if (live) {
    screen.draw("waiting for a status from run '" + run_id + "' on DDS domain " +
                std::to_string(settings.domain_id) + ", partition " + node.partition() + " ...\n");
  }
  double waited = 0.0, noted = kSilenceNoteS;
  while (!transport::stop_requested()) {
    auto s = status.take(0.2);
    for (auto& h : beats.take_all(256, 0.0)) view.add(h.message);
    if (!s) {
      waited += 0.2;
      if (!a.once && waited >= noted && view.empty()) {
        std::cerr << "no status yet from run '" << run_id << "' on DDS domain "
                  << settings.domain_id << ", partition " << node.partition() << " after " << noted
                  << " s; a run started by `graphprox train` has a partition of its "
                  << "own: watch it with --run-dir\n";
        noted *= 4;
      }
      if (give_up && waited >= a.timeout_s) {
        std::cerr << "error: no status from run '" << run_id << "' on DDS domain "
                  << settings.domain_id << ", partition " << node.partition() << " within "
                  << a.timeout_s
                  << " s (is its learner running, with this run id, domain and partition?)\n";
        node.shutdown();
        return 1;
      }
      continue;
    }
    waited = 0.0;
    view.add(s->message);
    if (a.json) {
      std::cout << proto_to_json_line(s->message) << std::endl;
    } else if (live) {
      screen.draw(view.dashboard(terminal_width(), colour));
    } else {
      std::fputs(view.lines().c_str(), stdout);
      std::fflush(stdout);
    }
    if (a.once || s->message.finished()) break;
  }
  node.shutdown();
  return 0;
}

}  // namespace

Action add_monitor_command(CLI::App& app) {
  auto args = std::make_shared<MonitorArgs>();
  CLI::App* cmd = app.add_subcommand("monitor", "Show a run's status and actors live");
  cmd->add_option("--config", args->config, "Run configuration (run id and DDS settings)");
  cmd->add_option("--run-id", args->run_id, "Run id (default: the config's, else graphprox)");
  cmd->add_option("--run-dir", args->run_dir,
                  "A run folder: watch the run that trains into it (its dds.json says where; "
                  "waits for it to appear)");
  cmd->add_option("--partition", args->partition,
                  "DDS partition (default: the run's, graphprox.<run id>)");
  cmd->add_flag("--once", args->once, "Print one status and exit");
  cmd->add_flag("--json", args->json, "Status as JSON lines");
  cmd->add_flag("--plain", args->plain, "One line per status even on a terminal");
  cmd->add_option("--timeout", args->timeout_s,
                  "Give up (exit 1) when no status arrived for this many seconds (default: 30 "
                  "with --once, else wait on)")
      ->check(CLI::PositiveNumber);
  return [args, cmd] { return run_monitor(*args, *cmd); };
}

}  // namespace gp::cli
