#pragma once
// The flags that say which instances a command runs on — --config F, or
// --map F [--scen F] --agents N — plus the episode and planner limits, shared
// by eval, plan and render.

#include <CLI/CLI.hpp>
#include <memory>
#include <string>
#include <vector>

#include "config/run_config.h"
#include "eval/controller.h"
#include "eval/evaluation.h"

namespace gp::cli {

struct SetupFlags {
  std::string config, map, scen;
  int agents = 0;
  int max_steps = 0;
  std::string goal_rule;  // "stay" or "standard"; empty: the config's
  double time_limit_s = 0.0;
  // Learned methods: --policy [METHOD=]FILE (repeatable), --policy-mode.
  std::vector<std::string> policies;
  std::string policy_mode;   // empty: what the policy file records, else sample
  std::string policy_order;  // simultaneous, ranked or reserved; empty: the policy file's
  double policy_temperature = 1.0;
};

void add_setup_flags(CLI::App& cmd, SetupFlags& flags);

// The setup the flags describe; InputError naming the flag or file otherwise.
RunSetup make_setup(const SetupFlags& flags, const CLI::App& cmd);

// Method settings from the config's `planners` section and --time-limit.
MethodOptions method_options(const RunSetup& setup, const SetupFlags& flags, const CLI::App& cmd);

// The controller for a method of cli/methods.h; one with a policy kind
// ("graphprox", "mappo") runs its --policy file, else default_policy(kind). InputError
// naming the flag or file otherwise.
// `policy_used`, when given, receives the policy file it runs (empty for a
// method without one).
std::unique_ptr<Controller> make_method(const std::string& method, const RunSetup& setup,
                                        const SetupFlags& flags, const CLI::App& cmd,
                                        std::string* policy_used = nullptr);

// The committed policy of a kind ("graphprox", "mappo") that a learned
// method runs when no --policy serves it: <GRAPHPROX_POLICY_DIR>/<kind>/policy.pt,
// the folder taken from the environment variable of that name when it is set,
// else from the CMake cache variable.
std::string default_policy(const std::string& kind);

// Every method name make_method accepts, comma separated, for --help.
std::string method_names();

// --seed when the command line gives one (InputError when negative), else
// the config's evaluation seed.
uint64_t seed_flag(long long seed, const RunSetup& setup, const CLI::App& cmd);

// Episode `episode` (from 1, as eval's progress lines count) of
// `graphprox eval --seed S`, recorded frame by frame: the same task, the same
// simulator tie-breakers (the simulator is reset for each episode before it,
// as eval's is) and the same method seed. What plan and render show.
// InputError for an episode below 1, or above 1 with lifelong goals (their
// draws depend on the steps of the episodes before).
struct RecordedTask {
  Task task;
  RecordedEpisode recorded;
};
RecordedTask record_eval_episode(const RunSetup& setup, Controller& controller, uint64_t seed,
                                 int episode);
// The --episode option of plan and render.
void add_episode_flag(CLI::App& cmd, int* episode);

}  // namespace gp::cli
