// graphprox render: one episode (an episode of `eval`, the first unless --episode, as `plan`
// runs it) drawn as an animated SVG (viz/episode_svg.h).

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "cli/commands.h"
#include "cli/output_file.h"
#include "cli/setup_flags.h"
#include "config/run_config.h"
#include "eval/evaluation.h"
#include "util/input_error.h"
#include "viz/episode_svg.h"

namespace gp::cli {
namespace {

struct RenderArgs {
  std::string method, out, title;
  SetupFlags setup;
  long long seed = -1;
  int episode = 1;
  EpisodeSvgOptions svg;
};

// A .map file by its name; generator settings as they are.
std::string map_label(const RunSetup& setup) {
  const std::filesystem::path p(setup.map_source);
  return p.extension() == ".map" ? p.filename().string() : setup.map_source;
}

int run_render(RenderArgs a, CLI::App& cmd) {
  const RunSetup setup = make_setup(a.setup, cmd);
  const uint64_t seed = seed_flag(a.seed, setup, cmd);
  std::unique_ptr<Controller> controller = make_method(a.method, setup, a.setup, cmd);
  check_output(a.out);

  const EpisodeTrace trace =
      record_eval_episode(setup, *controller, seed, a.episode).recorded.trace;
  if (a.svg.still_frame >= trace.frames()) {
    throw InputError("--frame", 0,
                     std::to_string(a.svg.still_frame) + " is past the episode's last step " +
                         std::to_string(trace.frames() - 1));
  }
  a.svg.title = a.title.empty()
                    ? controller->name() + " · " + map_label(setup) + " · " +
                          std::to_string(setup.robots) + " robots · seed " + std::to_string(seed)
                    : a.title;
  a.svg.obstacle_label = setup.config.map().has_warehouse() ? "shelf" : "obstacle";
  const std::string svg = episode_svg(*setup.map, trace, a.svg);
  write_output(a.out, svg);
  const EpisodeMetrics& m = trace.metrics();
  const std::string outcome = trace.lifelong()
                                  ? lifelong_summary(m)
                                  : std::to_string(m.arrived) + "/" + std::to_string(m.robots) +
                                        " arrived, makespan " + std::to_string(m.makespan);
  std::printf("%s: %s, collisions %lld, %d steps drawn, %.1f kB\n", controller->name().c_str(),
              outcome.c_str(), static_cast<long long>(m.collisions()), trace.frames() - 1,
              svg.size() / 1000.0);
  std::fflush(stdout);
  spdlog::info("wrote {}", a.out);
  return 0;
}

}  // namespace

Action add_render_command(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "Draw one episode as an animated SVG (plays in a loop in any browser)");
  cmd->add_option("--method", args->method, "Method (" + method_names() + ")")->required();
  add_setup_flags(*cmd, args->setup);
  cmd->add_option("--seed", args->seed, "Task and method seed (default: config, else 1)");
  add_episode_flag(*cmd, &args->episode);
  cmd->add_option("--out", args->out, "Where to write the SVG")->required();
  cmd->add_option("--title", args->title, "First header line (default: method, map, robots, seed)");
  cmd->add_option("--step-seconds", args->svg.step_seconds,
                  "Playback time of one step (default 0.2)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--hold-seconds", args->svg.hold_seconds,
                  "Time the last step stays before the loop restarts (default 2)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--trail", args->svg.trail_steps,
                  "Trail: where each robot was this many steps back, 0 for none (default 4)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--frame", args->svg.still_frame,
                  "Draw a still picture of this step instead of the animation")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--cell-px", args->svg.cell_px,
                  "Pixels per cell (default: from the map's width, 6 to 24)")
      ->check(CLI::Range(2, 200));
  return [args, cmd] { return run_render(*args, *cmd); };
}

}  // namespace gp::cli
