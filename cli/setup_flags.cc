#include "cli/setup_flags.h"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>

#include "cli/methods.h"
#include "sim/warehouse_sim.h"
#include "util/closest_name.h"
#include "util/input_error.h"

namespace gp::cli {

void add_setup_flags(CLI::App& cmd, SetupFlags& f) {
  cmd.add_option("--config", f.config, "Run configuration (.textproto)");
  cmd.add_option("--map", f.map, "MovingAI .map file");
  cmd.add_option("--scen", f.scen, "MovingAI .scen file (its first N rows are episode 0)");
  cmd.add_option("--agents", f.agents, "Number of robots (overrides the config)");
  cmd.add_option("--max-steps", f.max_steps, "Episode time limit (default: config, else 500)");
  cmd.add_option("--goal-rule", f.goal_rule,
                 "stay (a robot on its goal is done) or standard (textbook MAPF: it may leave "
                 "again) (default: config, else stay)")
      ->check(CLI::IsMember({"stay", "standard"}));
  cmd.add_option("--time-limit", f.time_limit_s,
                 "Planner compute limit per instance, s (default: config, else 300)");
  cmd.add_option("--policy", f.policies,
                 "Exported policy for a learned method: FILE, or METHOD=FILE (repeatable) "
                 "(default: the committed " +
                     default_policy("graphprox") + ", and likewise for mappo)");
  cmd.add_option("--policy-mode", f.policy_mode,
                 "Learned methods: sample from the policy or take its most likely action (argmax) "
                 "(default: what the policy file records, else sample)")
      ->check(CLI::IsMember({"sample", "argmax"}));
  cmd.add_option(
         "--policy-temperature", f.policy_temperature,
         "When sampling: draw from softmax(logits / T) (default: the policy file's, else 1)")
      ->check(CLI::Range(0.01, 100.0));
  cmd.add_option("--policy-order", f.policy_order,
                 "Learned methods: robots choose at once (simultaneous), or in PIBT's order, "
                 "each reading the moves of those above it (ranked; policies with intent "
                 "exchange), and never taking a cell one of them has taken (reserved) "
                 "(default: what the policy file records, else simultaneous)")
      ->check(CLI::IsMember({"simultaneous", "ranked", "reserved"}));
}

RunSetup make_setup(const SetupFlags& f, const CLI::App& cmd) {
  const bool from_config = !f.config.empty();
  if (from_config && (!f.map.empty() || !f.scen.empty())) {
    throw InputError("--config", 0, "give either --config or --map/--scen, not both");
  }
  RunSetup setup;
  if (from_config) {
    setup = load_run_config(f.config);
    if (cmd.count("--agents")) set_robots(setup, f.agents, "--agents", 0);
  } else {
    if (f.map.empty() && f.scen.empty()) {
      throw InputError("--map", 0, "give --config, or --map [--scen] --agents N");
    }
    if (!cmd.count("--agents")) throw InputError("--agents", 0, "required with --map/--scen");
    setup = setup_from_files(f.map, f.scen, f.agents);
  }
  if (cmd.count("--max-steps")) {
    if (f.max_steps < 1) {
      throw InputError("--max-steps", 0, "must be at least 1, got " + std::to_string(f.max_steps));
    }
    setup.sim.max_steps = f.max_steps;
  }
  setup.planner_limits.max_steps = setup.sim.max_steps;
  if (cmd.count("--goal-rule")) {
    setup.sim.goal_rule = f.goal_rule == "standard" ? GoalRule::kStandard : GoalRule::kStay;
    if (setup.sim.goal_rule == GoalRule::kStandard && setup.sim.lifelong_goals)
      throw InputError(
          "--goal-rule", 0,
          "\"standard\" is a rule for one-shot episodes; the config has lifelong goals");
  }
  setup.planner_limits.goal_rule = setup.sim.goal_rule;
  if (cmd.count("--time-limit")) {
    if (!(f.time_limit_s > 0.0 && f.time_limit_s <= 86400.0)) {
      throw InputError("--time-limit", 0,
                       "must be in (0, 86400] seconds, got " + std::to_string(f.time_limit_s));
    }
    setup.planner_limits.time_limit_s = f.time_limit_s;
  }
  return setup;
}

MethodOptions method_options(const RunSetup& setup, const SetupFlags& /*flags*/,
                             const CLI::App& /*cmd*/) {
  MethodOptions o;
  o.limits = setup.planner_limits;
  o.greedy_epsilon = setup.greedy_epsilon;
  return o;
}

std::string method_names() { return cli_methods().names(); }

std::string default_policy(const std::string& kind) {
  const char* dir = std::getenv("GRAPHPROX_POLICY_DIR");
  const std::filesystem::path root = dir && *dir ? dir : GRAPHPROX_POLICY_DIR;
  return (root / kind / "policy.pt").string();
}

namespace {
// The one error for a method name nobody knows: every method, classical and learned.
[[noreturn]] void unknown_method(const std::string& method) {
  std::vector<std::string> names;
  const std::string all = method_names();
  for (size_t b = 0, e; b < all.size(); b = e + 2) {
    e = std::min(all.find(", ", b), all.size());
    names.push_back(all.substr(b, e - b));
  }
  const std::string near = closest_name(method, names);
  throw InputError("--method", 0,
                   "unknown method '" + method + "' (known: " + all + ")" +
                       (near.empty() ? "" : "; did you mean '" + near + "'?"));
}
}  // namespace

std::unique_ptr<Controller> make_method(const std::string& method, const RunSetup& setup,
                                        const SetupFlags& flags, const CLI::App& cmd,
                                        std::string* policy_used) {
  const MethodInfo* info = cli_methods().find(method);
  if (!info) unknown_method(method);
  MethodRequest request;
  request.method = method;
  request.options = method_options(setup, flags, cmd);
  if (info->policy_kind.empty()) return info->make(request);
  // METHOD=FILE entries name their method; graphprox=FILE also serves
  // graphprox+shield and graphprox+pibt unless they have their own entry; a bare FILE serves the
  // methods of the kind its policy was trained as.
  const std::string& kind = info->policy_kind;
  std::vector<std::string> exact, candidates;
  for (const std::string& p : flags.policies) {
    const size_t eq = p.find('=');
    const MethodInfo* named =
        eq == std::string::npos ? nullptr : cli_methods().find(p.substr(0, eq));
    if (named && !named->policy_kind.empty()) {
      if (named->name == method) exact.push_back(p.substr(eq + 1));
      if (named->name == kind) candidates.push_back(p.substr(eq + 1));
    } else if (policy_kind(p) == kind) {
      candidates.push_back(p);
    }
  }
  if (!exact.empty()) candidates = exact;
  if (candidates.empty()) {
    const std::string committed = default_policy(kind);
    if (!std::filesystem::exists(committed)) {
      throw InputError("--policy", 0,
                       "method " + method + " needs --policy FILE (an exported " + kind +
                           " policy); the committed default " + committed + " is not there");
    }
    candidates.push_back(committed);
  }
  if (candidates.size() > 1)
    throw InputError("--policy", 0,
                     "several policies for method " + method + "; give one, or name it with " +
                         method + "=FILE");
  request.policy_path = candidates.front();
  if (policy_used) *policy_used = request.policy_path;
  if (cmd.count("--policy-mode"))
    request.decoding.mode =
        flags.policy_mode == "argmax" ? PolicyMode::kArgmax : PolicyMode::kSample;
  if (cmd.count("--policy-temperature")) request.decoding.temperature = flags.policy_temperature;
  if (cmd.count("--policy-order")) request.decoding.order = flags.policy_order;
  return info->make(request);
}

uint64_t seed_flag(long long seed, const RunSetup& setup, const CLI::App& cmd) {
  if (!cmd.count("--seed")) return setup.eval_seed;
  if (seed < 0) throw InputError("--seed", 0, "must be >= 0, got " + std::to_string(seed));
  return static_cast<uint64_t>(seed);
}

RecordedTask record_eval_episode(const RunSetup& setup, Controller& controller, uint64_t seed,
                                 int episode) {
  if (episode < 1) throw InputError("--episode", 0, "must be >= 1, got " + std::to_string(episode));
  if (episode > 1 && setup.sim.lifelong_goals) {
    throw InputError("--episode", 0,
                     "must be 1 with lifelong goals (their draws depend on the steps of the "
                     "episodes before), got " +
                         std::to_string(episode));
  }
  RecordedTask e;
  auto tasks = setup.make_tasks(seed);
  WarehouseSim sim(setup.map, setup.sim, setup.robots, seed);
  const auto index = static_cast<uint64_t>(episode - 1);
  // Each reset draws the next tie-breakers, as eval's one simulator does.
  for (uint64_t k = 0; k < index; ++k) {
    tasks->make(k, e.task);
    sim.reset(e.task, k);
  }
  tasks->make(index, e.task);
  spdlog::info("{}: {} robots on {}, episode {}", controller.name(), setup.robots, setup.map_source,
               episode);
  e.recorded = record_episode(sim, controller, e.task, index, method_seed(seed, index));
  return e;
}

void add_episode_flag(CLI::App& cmd, int* episode) {
  cmd.add_option("--episode", *episode,
                 "Which episode of `graphprox eval` with the same flags, from 1 (default 1)");
}

}  // namespace gp::cli
