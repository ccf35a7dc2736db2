// graphprox report: the results page (RESULTS.md) from `graphprox eval
// --json` files and packaged policies (`graphprox package`). Every figure on
// the page comes from those files; the page says which command made it.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

#include "cli/commands.h"
#include "cli/output_file.h"
#include "util/atomic_file.h"
#include "util/input_error.h"
#include "util/json_reader.h"

namespace gp::cli {
namespace {

namespace fs = std::filesystem;

struct Named {
  std::string name, path;
};

struct ReportArgs {
  std::vector<std::string> sections;  // TITLE=EVAL.json
  std::vector<std::string> sweeps;    // TITLE=EVAL.json,...: lifelong throughput against robots
  std::vector<std::string> policies;  // NAME=PACKAGE_DIR
  std::string paper_targets;          // section title checked against the 40x40/30 targets
  std::string scale_targets;          // section title checked against the 100-robot targets
  std::string notes;                  // a Markdown file appended as written
  std::string out;
  std::string command;  // the command line, for the page's header
};

Named split_named(const std::string& arg, const char* flag) {
  const size_t eq = arg.rfind('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
    throw InputError(flag, 0, "expected NAME=FILE, got '" + arg + "'");
  return {arg.substr(0, eq), arg.substr(eq + 1)};
}

std::string fmt(double v, int decimals) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// "mean ± std" of a {"mean", "std"} object.
std::string mean_std(const Json& m, const std::string& key, int decimals) {
  if (!m.has(key) || m[key]["mean"].type != Json::Type::kNumber) return "n/a";  // null: NaN
  return fmt(m[key]["mean"].number, decimals) + " ± " + fmt(m[key]["std"].number, decimals);
}

double mean_of(const Json& methods, const std::string& method, const std::string& key) {
  return methods[method][key]["mean"].number;
}

const char* const kMetricDefinitions = R"(## Metric definitions

The same for every method (`common/sim/episode_metrics.h`); each figure is the
mean ± standard deviation over the episodes of a setting.

- **goal rule** (in each section's line): `stay`, a robot on its goal is done
  and stays there; `standard`, the textbook MAPF rule, it may leave again and
  the episode ends when all are on their goals at once.
- **success %**: robots on their goal when the episode ends, percent of robots.
- **all-success %**: episodes in which every robot reached its goal.
- **makespan**: the step at which the last robot arrived; the time limit when
  some robot never did.
- **sum of costs**: per robot, the step of its final arrival (the time limit if
  it never arrived), summed over robots.
- **SoC / shortest**: the sum of costs over the sum of each robot's
  shortest-path distance to its goal (a lower bound of any plan's), over the
  episodes in which every robot arrived; 1.000 means every robot took a
  shortest path without waiting. Only in sections measured since it was
  added.
- **collisions**: conflicts the simulator prevented (vertex: robots minus one
  per contested cell; edge: one per attempted swap), per episode. Moves are
  never executed into a conflict, so this counts attempts.
- **avg path**: moves made per robot that arrived (waits excluded), averaged
  over the episodes where at least one robot arrived.
- **decision ms**: wall time of one `act()` call for the whole fleet, one
  thread; for CBS the plan is computed in the first call, so its cost shows in
  **solve s** (planning plus every step of the episode).
- **timeouts**: episodes where a planner gave up at its time or node limit (its
  robots then wait in place, which the other columns count).

The paper's figures cannot all hold as printed: a makespan of 285 steps
with average paths of 18–19 steps would have the last robot arrive about 15×
later than the average one under an optimal planner. We do not try to match
its makespan; the tables above give ours by the definitions here, beside the
average path.
)";

const char* const kPaperTable = R"(### The paper's table (reference, not measured here)

| method | success % | makespan | collisions | avg path |
| --- | --- | --- | --- | --- |
| random walk | 42.1 | >500 (timeout) | 18.5 | n/a |
| CBS (optimal) | 100.0 | 285 | 0.0 | 18.2 |
| vanilla MAPPO (CNN) | 88.3 | 410 | 5.2 | 21.8 |
| GraphProx | 99.5 | 305 | 0.3 | 19.1 |
)";

// The goal rule an eval file's tasks ran under; files from before the
// standard rule existed ran under the stay rule.
std::string goal_rule_of(const Json& tasks) {
  return tasks.has("goal_rule") ? tasks["goal_rule"].string : "stay";
}

// One file's methods, each name followed by " (LABEL)" when the file was
// named as PATH#LABEL (two policies of one method in one section).
Json read_labelled(const std::string& entry, std::string& path) {
  const size_t hash = entry.rfind('#');
  path = entry.substr(0, hash);
  Json j = read_json_file(path);
  if (hash == std::string::npos) return j;
  const std::string label = entry.substr(hash + 1);
  if (label.empty()) throw InputError(entry, 0, "empty label after '#'");
  try {
    Json renamed = j["methods"];
    renamed.object.clear();
    for (const auto& [name, m] : j["methods"].object) renamed.object[name + " (" + label + ")"] = m;
    j.object["methods"] = renamed;
  } catch (const JsonError& e) {
    throw InputError(path, 0, std::string("not a graphprox eval file: ") + e.what());
  }
  return j;
}

// The files of one section, comma separated, merged: every file must hold the
// same tasks (map, robots, episodes, seed, time limit, goal rule), and a
// method may appear in only one of them.
Json read_section(const std::string& paths) {
  Json merged;
  std::string first;
  std::stringstream list(paths);
  for (std::string entry; std::getline(list, entry, ',');) {
    std::string path;
    const Json j = read_labelled(entry, path);
    try {
      if (first.empty()) {
        merged = j;
        first = path;
        continue;
      }
      for (const char* k : {"map", "robots", "episodes", "seed", "max_steps", "source"}) {
        const Json &a = merged["tasks"][k], &b = j["tasks"][k];
        if (a.type != b.type || a.number != b.number || a.string != b.string)
          throw InputError(path, 0, std::string("tasks.") + k + " differs from " + first);
      }
      if (goal_rule_of(merged["tasks"]) != goal_rule_of(j["tasks"]))
        throw InputError(path, 0, "tasks.goal_rule differs from " + first);
      for (const auto& [name, m] : j["methods"].object) {
        if (merged["methods"].has(name))
          throw InputError(path, 0, "method " + name + " is also in " + first);
        merged.object["methods"].object[name] = m;
      }
    } catch (const JsonError& e) {
      throw InputError(path, 0, std::string("not a graphprox eval file: ") + e.what());
    }
  }
  if (first.empty()) throw InputError("--section", 0, "no file named");
  return merged;
}

void write_section(std::ostream& out, const std::string& title, const std::string& path,
                   const Json& j) {
  const Json& t = j["tasks"];
  out << "## " << title << "\n\n";
  out << "`" << path << "`: " << t["map"].string << " (" << fmt(t["free_cells"].number, 0)
      << " free cells), " << fmt(t["robots"].number, 0) << " robots, "
      << fmt(t["episodes"].number, 0) << " episodes, seed " << fmt(t["seed"].number, 0)
      << ", time limit " << fmt(t["max_steps"].number, 0) << " steps, ";
  const bool lifelong = t.has("lifelong_goals") && t["lifelong_goals"].boolean;
  if (lifelong) {
    out << "lifelong goals from "
        << (t.has("goal_source") ? t["goal_source"].string : std::string("uniform free cells"));
  } else {
    out << "goal rule " << goal_rule_of(t);
  }
  if (t.has("planner_time_limit_s"))
    out << ", planner limit " << fmt(t["planner_time_limit_s"].number, 0) << " s per episode";
  if (t.has("config")) out << "; config `" << t["config"].string << "`";
  out << ".";
  if (j.has("machine")) out << " Measured on " << j["machine"].string;
  if (j.has("generated_utc")) out << " at " << j["generated_utc"].string;
  out << ".\n\n";
  if (lifelong) {
    out << "| method | goals / step | tasks / step | service mean | service p95 | collisions / "
           "robot-step | decision ms | solve s |\n";
    out << "| --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (const auto& [name, m] : j["methods"].object) {
      out << "| " << name << " | " << mean_std(m, "throughput", 3) << " | "
          << mean_std(m, "tasks_per_step", 3) << " | " << mean_std(m, "service_time_mean", 1)
          << " | " << mean_std(m, "service_time_p95", 1) << " | "
          << mean_std(m, "collisions_per_robot_step", 4) << " | " << mean_std(m, "decision_ms", 3)
          << " | " << mean_std(m, "solve_s", 3) << " |\n";
    }
    out << "\n";
    return;
  }
  // Files written before the ratio existed have no such column.
  bool ratio = false;
  for (const auto& [name, m] : j["methods"].object) ratio |= m.has("soc_over_shortest");
  out << "| method | success % | makespan | collisions | avg path | all-success % | sum of costs "
      << (ratio ? "| SoC / shortest " : "") << "| decision ms | solve s | timeouts |\n";
  out << "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |" << (ratio ? " --- |" : "")
      << "\n";
  for (const auto& [name, m] : j["methods"].object) {
    out << "| " << name << " | " << mean_std(m, "success_rate", 1) << " | "
        << mean_std(m, "makespan", 1) << " | " << mean_std(m, "collisions", 2) << " | "
        << mean_std(m, "avg_path_length", 1) << " | " << mean_std(m, "all_success_rate", 1) << " | "
        << mean_std(m, "sum_of_costs", 0) << " | ";
    if (ratio) out << mean_std(m, "soc_over_shortest", 3) << " | ";
    out << mean_std(m, "decision_ms", 3) << " | " << mean_std(m, "solve_s", 3) << " | "
        << fmt(m["timeouts"].number, 0) << "/" << fmt(m["episodes"].number, 0) << " |\n";
  }
  out << "\n";
}

// Lifelong throughput against the robot count: one row per file (each its
// own robot count on the same floor), goals per step of each method.
void write_sweep(std::ostream& out, const std::string& title, const std::string& paths) {
  std::vector<std::pair<std::string, Json>> files;
  std::vector<std::string> methods;
  std::stringstream list(paths);
  for (std::string entry; std::getline(list, entry, ',');) {
    std::string path;
    Json j = read_labelled(entry, path);
    try {
      if (!j["tasks"].has("lifelong_goals") || !j["tasks"]["lifelong_goals"].boolean)
        throw InputError(path, 0, "not a lifelong evaluation (--sweep takes lifelong files)");
      if (!files.empty() && j["tasks"]["map"].string != files.front().second["tasks"]["map"].string)
        throw InputError(path, 0, "another map than " + files.front().first);
      for (const auto& [name, m] : j["methods"].object) {
        (void)m;
        if (std::find(methods.begin(), methods.end(), name) == methods.end())
          methods.push_back(name);
      }
    } catch (const JsonError& e) {
      throw InputError(path, 0, std::string("not a graphprox eval file: ") + e.what());
    }
    files.emplace_back(path, std::move(j));
  }
  if (files.empty()) throw InputError("--sweep", 0, "no file named");
  const Json& t = files.front().second["tasks"];
  out << "## " << title << "\n\n";
  out << t["map"].string << " (" << fmt(t["free_cells"].number, 0)
      << " free cells), lifelong goals from "
      << (t.has("goal_source") ? t["goal_source"].string : std::string("uniform free cells"))
      << ", " << fmt(t["max_steps"].number, 0) << " steps, goals per step (mean ± std over "
      << fmt(t["episodes"].number, 0) << " episodes); files `" << paths << "`.\n\n";
  out << "| robots |";
  for (const std::string& m : methods) out << " " << m << " |";
  out << "\n| --- |";
  for (size_t k = 0; k < methods.size(); ++k) out << " --- |";
  out << "\n";
  for (const auto& [path, j] : files) {
    out << "| " << fmt(j["tasks"]["robots"].number, 0) << " |";
    for (const std::string& m : methods)
      out << " " << (j["methods"].has(m) ? mean_std(j["methods"][m], "throughput", 3) : "") << " |";
    out << "\n";
  }
  out << "\n";
}

struct Target {
  std::string what, measured;
  bool met;
};

void write_targets(std::ostream& out, const std::vector<Target>& targets) {
  out << "| target | measured | met |\n| --- | --- | --- |\n";
  for (const Target& t : targets)
    out << "| " << t.what << " | " << t.measured << " | " << (t.met ? "yes" : "**no**") << " |\n";
  out << "\n";
}

std::vector<Target> paper_targets(const Json& methods) {
  std::vector<Target> t;
  if (!methods.has("graphprox")) throw InputError("--paper-targets", 0, "no graphprox method");
  const double success = mean_of(methods, "graphprox", "success_rate");
  const double collisions = mean_of(methods, "graphprox", "collisions");
  t.push_back({"GraphProx success ≥ 99.5%", fmt(success, 1) + "%", success >= 99.5});
  t.push_back({"collisions ≤ 0.3 per episode", fmt(collisions, 2), collisions <= 0.3});
  if (methods.has("cbs")) {
    const double path = mean_of(methods, "graphprox", "avg_path_length");
    const double cbs_path = mean_of(methods, "cbs", "avg_path_length");
    const double span = mean_of(methods, "graphprox", "makespan");
    const double cbs_span = mean_of(methods, "cbs", "makespan");
    t.push_back({"avg path within 5% of CBS (" + fmt(cbs_path, 1) + ")",
                 fmt(path, 1) + " (" + fmt(100.0 * (path / cbs_path - 1.0), 1) + "%)",
                 path <= 1.05 * cbs_path});
    t.push_back({"makespan within 10% of CBS (" + fmt(cbs_span, 1) + ")",
                 fmt(span, 1) + " (" + fmt(100.0 * (span / cbs_span - 1.0), 1) + "%)",
                 span <= 1.10 * cbs_span});
  }
  if (methods.has("graphprox+shield")) {
    const double shielded = mean_of(methods, "graphprox+shield", "collisions");
    const double shielded_success = mean_of(methods, "graphprox+shield", "success_rate");
    t.push_back({"with the conflict shield: collisions ≤ 0.3, success ≥ 99.5%",
                 fmt(shielded, 2) + ", " + fmt(shielded_success, 1) + "%",
                 shielded <= 0.3 && shielded_success >= 99.5});
  }
  if (methods.has("mappo")) {
    const double mappo = mean_of(methods, "mappo", "success_rate");
    t.push_back({"ahead of vanilla MAPPO (" + fmt(mappo, 1) + "% success)",
                 fmt(success - mappo, 1) + " points", success > mappo});
  }
  return t;
}

std::vector<Target> scale_targets(const Json& methods) {
  if (!methods.has("graphprox")) throw InputError("--scale-targets", 0, "no graphprox method");
  const double success = mean_of(methods, "graphprox", "success_rate");
  const double ms = mean_of(methods, "graphprox", "decision_ms");
  return {{"GraphProx success ≥ 97%", fmt(success, 1) + "%", success >= 97.0},
          {"decision well under 10 ms per step", fmt(ms, 2) + " ms", ms < 10.0}};
}

// A packaged policy (`graphprox package`): its folder and its summary.json.
struct Packaged {
  std::string dir;
  Json summary;
};

// The policy a stage started from (`init`, a summary's init_policy): the
// packaged one whose run ended with that very policy (same version,
// environment steps and wall time), since folders get renamed when a new
// default replaces them; else the folder its path names, if that still holds
// a summary.
std::optional<Packaged> started_from(const Json& init, const std::vector<Packaged>& packaged) {
  for (const Packaged& p : packaged) {
    const Json& s = p.summary;
    if (s.has("policy_version") && s.has("env_steps") && s.has("wall_s") &&
        s["policy_version"].number == init["version"].number &&
        s["env_steps"].number == init["env_steps"].number &&
        std::fabs(s["wall_s"].number - init["wall_s"].number) < 1e-3)
      return p;
  }
  const fs::path named = fs::path(init["path"].string).parent_path();
  if (!fs::exists(named / "summary.json")) return std::nullopt;
  return Packaged{named.string(), read_json_file((named / "summary.json").string())};
}

void write_policy(std::ostream& out, const std::string& name, const Packaged& policy,
                  const std::vector<Packaged>& packaged) {
  const std::string& dir = policy.dir;
  const Json& s = policy.summary;
  out << "### " << name << " (`" << dir << "`)\n\n";
  out << "- model: " << s["model"].string << "; config `" << dir << "/config.textproto`\n";
  out << "- trained: " << fmt(s["env_steps"].number, 0) << " environment steps ("
      << (s.has("robot_transitions") ? fmt(s["robot_transitions"].number, 0) + " robot-transitions"
                                     : std::string("robots per episode varied"))
      << "), " << fmt(s["updates"].number, 0) << " PPO updates, "
      << fmt(s["wall_s"].number / 60.0, 1) << " min wall on " << s["machine"].string
      << "; ended: " << s["end"].string << "\n";
  if (s.has("init_policy")) {
    const Json& init = s["init_policy"];
    out << "- started from `" << init["path"].string << "` (version "
        << fmt(init["version"].number, 0) << ", itself trained " << fmt(init["env_steps"].number, 0)
        << " environment steps in " << fmt(init["wall_s"].number / 60.0, 1) << " min)";
    // Earlier stages: each packaged policy's folder holds its own summary.json
    // (each read once, so a chain that names a folder twice ends).
    double steps = s["env_steps"].number, wall = s["wall_s"].number;
    int stages = 1;
    bool complete = false;
    std::set<fs::path> read{fs::weakly_canonical(dir)};
    for (Json at = init;;) {
      steps += at["env_steps"].number;
      wall += at["wall_s"].number;
      stages += at["env_steps"].number > 0;  // a re-exported network is no stage of its own
      const std::optional<Packaged> before = started_from(at, packaged);
      if (!before || !read.insert(fs::weakly_canonical(before->dir)).second) break;
      const Json& earlier = before->summary;
      if (!earlier.has("init_policy")) {
        complete = true;  // back to a first stage
        break;
      }
      at = earlier["init_policy"];
    }
    out << (complete ? "; in all, over " : "; over the ") << stages
        << (stages == 1 ? " stage" : " stages") << (complete ? "" : " recorded here") << ", "
        << fmt(steps, 0) << " environment steps, " << fmt(wall / 60.0, 1) << " min"
        << (complete ? "" : " (the stages before are not packaged)") << "\n";
  }
  out << "- rolling training success at the end: " << fmt(s["rolling_success_rate"].number, 1)
      << "% (all arrived: " << fmt(s["rolling_all_success_rate"].number, 1) << "%)\n\n";
  std::ifstream in(fs::path(dir) / "curve.jsonl");
  std::vector<Json> rows;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) rows.push_back(parse_json(line));
  }
  if (rows.empty()) return;
  // Runs with lifelong episodes also show their goals per step.
  bool lifelong = false;
  for (const Json& r : rows) lifelong |= r.has("throughput") && r["throughput"].number > 0;
  out << "| env steps | wall min | success % | all-success % | return | collisions | entropy |"
      << (lifelong ? " goals / step |" : "") << "\n";
  out << "| --- | --- | --- | --- | --- | --- | --- |" << (lifelong ? " --- |" : "") << "\n";
  const size_t keep = std::min<size_t>(rows.size(), 12);
  for (size_t k = 0; k < keep; ++k) {
    const Json& r = rows[keep == 1 ? rows.size() - 1 : k * (rows.size() - 1) / (keep - 1)];
    const auto num = [&](const char* f) { return r.has(f) ? r[f].number : NAN; };
    out << "| " << fmt(num("env_steps"), 0) << " | " << fmt(num("wall_s") / 60.0, 1) << " | "
        << fmt(num("success_rate"), 1) << " | " << fmt(num("all_success_rate"), 1) << " | "
        << fmt(num("episode_return"), 2) << " | " << fmt(num("collisions"), 2) << " | "
        << fmt(num("entropy"), 3) << " |";
    if (lifelong) out << " " << fmt(num("throughput"), 3) << " |";
    out << "\n";
  }
  out << "\n";
}

int run_report(const ReportArgs& a) {
  std::ostringstream out;
  out << "# GraphProx results\n\n";
  out << "Generated by `" << a.command << "`";
  out << " from the evaluation files and packaged policies named below; regenerate it, do not "
         "edit it.\n\n";
  for (const std::string& arg : a.sections) {
    const Named s = split_named(arg, "--section");
    const Json j = read_section(s.path);
    try {
      write_section(out, s.name, s.path, j);
      if (s.name == a.paper_targets) {
        write_targets(out, paper_targets(j["methods"]));
        out << kPaperTable << "\n";
      }
      if (s.name == a.scale_targets) write_targets(out, scale_targets(j["methods"]));
    } catch (const JsonError& e) {
      throw InputError(s.path, 0, std::string("not a graphprox eval file: ") + e.what());
    }
  }
  for (const std::string& arg : a.sweeps) {
    const Named s = split_named(arg, "--sweep");
    write_sweep(out, s.name, s.path);
  }
  if (!a.policies.empty()) out << "## Training\n\n";
  std::vector<Named> names;
  std::vector<Packaged> packaged;
  for (const std::string& arg : a.policies) {
    names.push_back(split_named(arg, "--policy"));
    packaged.push_back({names.back().path,
                        read_json_file((fs::path(names.back().path) / "summary.json").string())});
  }
  for (size_t k = 0; k < names.size(); ++k) {
    try {
      write_policy(out, names[k].name, packaged[k], packaged);
    } catch (const JsonError& e) {
      throw InputError(names[k].path, 0, std::string("not a packaged policy: ") + e.what());
    }
  }
  out << kMetricDefinitions;
  if (!a.notes.empty()) out << "\n" << read_file(a.notes);
  write_output(a.out, out.str());
  std::cout << "wrote " << a.out << "\n";
  return 0;
}

}  // namespace

Action add_report_command(CLI::App& app, std::string command_line) {
  auto args = std::make_shared<ReportArgs>();
  args->command = std::move(command_line);
  CLI::App* cmd = app.add_subcommand(
      "report", "The results page (Markdown) from eval JSON files and packaged policies");
  cmd->add_option("--section", args->sections,
                  "TITLE=EVAL.json[,EVAL.json...]: one table per section, the files' methods "
                  "merged (repeatable); EVAL.json#LABEL names that file's methods "
                  "\"METHOD (LABEL)\"")
      ->required();
  cmd->add_option("--sweep", args->sweeps,
                  "TITLE=EVAL.json[,EVAL.json...]: lifelong goals per step against the robot "
                  "count, a row per file (repeatable)");
  cmd->add_option("--policy", args->policies, "NAME=DIR of `graphprox package` (repeatable)");
  cmd->add_option("--paper-targets", args->paper_targets,
                  "Section checked against the 40x40/30 targets");
  cmd->add_option("--scale-targets", args->scale_targets,
                  "Section checked against the 100-robot targets");
  cmd->add_option("--notes", args->notes, "Markdown appended as written");
  cmd->add_option("--out", args->out, "Page to write")->required();
  return [args] { return run_report(*args); };
}

}  // namespace gp::cli
