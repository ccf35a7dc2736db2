// graphprox plot RUN... --out FILE.svg: learning curves of one or more runs,
// overlaid, as one static SVG picture (common/viz/curve_plot.h). A RUN is a
// run folder (metrics.jsonl), a packaged policy (curve.jsonl) or a .jsonl
// file, optionally named: NAME=PATH.

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "cli/commands.h"
#include "cli/output_file.h"
#include "cli/training_log.h"
#include "util/input_error.h"
#include "viz/curve_plot.h"

namespace gp::cli {
namespace {

namespace fs = std::filesystem;

struct PlotArgs {
  std::vector<std::string> runs;  // [NAME=]PATH
  std::string out, x = "steps", metrics, title;
};

// Which rows of a log carry a metric.
enum class Source { kEpisodes, kUpdates };

struct Metric {
  const char* key;  // the Status field, and the --metrics name
  const char* title;
  const char* y_title;
  Source source;
  bool percent = false;  // a 0..100 axis
  // samples/s: a status with no PPO update in the second before it reports
  // 0, which is no rate of the training on the curve (a thinned curve.jsonl
  // keeps some of those rows).
  bool zero_is_no_value = false;
};

const Metric kMetrics[] = {
    {"success_rate", "success rate", "% of robots on goal", Source::kEpisodes, true},
    {"episode_return", "episode return", "return", Source::kEpisodes},
    {"makespan", "makespan", "steps", Source::kEpisodes},
    {"collisions", "collisions", "per episode", Source::kEpisodes},
    {"policy_loss", "policy loss", "loss", Source::kUpdates},
    {"value_loss", "value loss", "loss", Source::kUpdates},
    {"entropy", "entropy", "nats", Source::kUpdates},
    {"approx_kl", "approx KL", "KL", Source::kUpdates},
    {"samples_per_s", "samples/s", "robot-transitions/s", Source::kUpdates, false, true},
};

std::string metric_names() {
  std::string names;
  for (const Metric& m : kMetrics) names += (names.empty() ? "" : ", ") + std::string(m.key);
  return names;
}

std::vector<const Metric*> chosen_metrics(const std::string& list) {
  std::vector<const Metric*> out;
  if (list.empty()) {
    for (const Metric& m : kMetrics) out.push_back(&m);
    return out;
  }
  std::stringstream in(list);
  for (std::string name; std::getline(in, name, ',');) {
    name.erase(0, name.find_first_not_of(' '));
    name.erase(name.find_last_not_of(' ') + 1);
    const Metric* found = nullptr;
    for (const Metric& m : kMetrics)
      if (name == m.key) found = &m;
    if (!found)
      throw InputError("--metrics", 0, "unknown metric '" + name + "'; valid: " + metric_names());
    if (std::find(out.begin(), out.end(), found) == out.end()) out.push_back(found);
  }
  if (out.empty()) throw InputError("--metrics", 0, "names no metric; valid: " + metric_names());
  return out;
}

struct Run {
  std::string name, path;
  TrainingLog log;
};

// NAME=PATH, or PATH named after its folder (a metrics.jsonl or curve.jsonl
// file after the folder holding it, another file after its stem). An
// argument that exists as written is a path even if it holds '='.
Run parse_run(const std::string& arg) {
  Run r;
  std::error_code ec;
  const size_t eq = arg.find('=');
  if (eq != std::string::npos && !fs::exists(arg, ec)) {
    r.name = arg.substr(0, eq);
    r.path = arg.substr(eq + 1);
    if (r.name.empty() || r.path.empty()) throw InputError(arg, 0, "expected NAME=PATH or PATH");
    return r;
  }
  r.path = arg;
  fs::path p = fs::absolute(arg, ec).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  const std::string file = p.filename().string();
  if (fs::is_regular_file(p, ec))
    r.name = (file == "metrics.jsonl" || file == "curve.jsonl")
                 ? p.parent_path().filename().string()
                 : p.stem().string();
  else
    r.name = file;
  if (r.name.empty()) r.name = arg;
  return r;
}

// Wall-clock seconds in the unit that gives readable ticks.
struct WallUnit {
  double seconds;
  const char* name;
};
WallUnit wall_unit(const std::vector<Run>& runs) {
  double most = 0;
  for (const Run& r : runs)
    for (const LogRow& row : r.log.rows)
      if (std::isfinite(row.get("wall_s"))) most = std::max(most, row.get("wall_s"));
  if (most >= 3 * 3600) return {3600, "h"};
  if (most >= 3 * 60) return {60, "min"};
  return {1, "s"};
}

int run_plot(const PlotArgs& a) {
  const std::vector<const Metric*> metrics = chosen_metrics(a.metrics);
  std::vector<Run> runs;
  std::set<std::string> names;
  for (const std::string& arg : a.runs) {
    Run r = parse_run(arg);
    if (!names.insert(r.name).second) {
      throw InputError(arg, 0,
                       "run name '" + r.name + "' is given twice; name the runs: NAME=PATH");
    }
    runs.push_back(std::move(r));
  }
  check_output(a.out);  // before reading any log
  for (Run& r : runs) {
    r.log = read_training_log(find_training_log(r.path));
    spdlog::info("{}: {} rows from {}{}", r.name, r.log.rows.size(), r.log.path,
                 r.log.superseded
                     ? " (" + std::to_string(r.log.superseded) + " superseded by a resumed learner)"
                     : "");
  }

  viz::CurvePlot plot;
  const bool wall = a.x == "wall";
  const WallUnit unit = wall ? wall_unit(runs) : WallUnit{1, ""};
  plot.x_title = wall ? std::string("wall-clock time (") + unit.name + ")" : "environment steps";
  for (const Run& r : runs) plot.runs.push_back(r.name);
  // The legend names the runs.
  plot.title = a.title.empty() ? "Learning curves by " + plot.x_title : a.title;
  plot.columns = metrics.size() == 4 ? 2 : 3;
  for (const Metric* m : metrics) {
    viz::CurvePanel panel;
    panel.title = m->title;
    panel.y_title = m->y_title;
    if (m->percent) panel.y_min = 0, panel.y_max = 100;
    for (const Run& r : runs) {
      std::vector<viz::CurvePoint>& pts = panel.series.emplace_back();
      for (const LogRow& row : r.log.rows) {
        if (!(m->source == Source::kEpisodes ? has_episodes(row) : has_update(row))) continue;
        const double x = wall ? row.get("wall_s") / unit.seconds : row.get("env_steps");
        const double y = row.get(m->key);
        if (m->zero_is_no_value && y == 0) continue;
        if (std::isfinite(x) && std::isfinite(y)) pts.push_back({x, y});
      }
    }
    plot.panels.push_back(std::move(panel));
  }
  write_output(a.out, viz::curve_plot_svg(plot));
  std::cout << "wrote " << a.out << ": " << runs.size() << (runs.size() == 1 ? " run, " : " runs, ")
            << metrics.size() << " panels\n";
  return 0;
}

}  // namespace

Action add_plot_command(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plot", "Learning curves of one or more runs, overlaid, as one static SVG picture");
  cmd->add_option("runs", args->runs,
                  "[NAME=]PATH: a run folder (metrics.jsonl), a packaged policy (curve.jsonl) or "
                  "a .jsonl file; NAME defaults to the folder's name")
      ->required();
  cmd->add_option("--out", args->out, "The SVG file to write")->required();
  cmd->add_option("--x", args->x, "x axis: steps (env_steps, default) or wall (wall_s)")
      ->check(CLI::IsMember({"steps", "wall"}));
  cmd->add_option("--metrics", args->metrics,
                  "Panels, comma separated (default all): " + metric_names());
  cmd->add_option("--title", args->title,
                  "Title line (default: \"Learning curves by\" the x axis)");
  return [args] { return run_plot(*args); };
}

}  // namespace gp::cli
