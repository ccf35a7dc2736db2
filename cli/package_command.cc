// graphprox package --run-dir D --out DIR: a finished run made small enough
// to commit (policies/): policy.pt (checked, and recording the
// decoding eval should use: --policy-mode, default sample), the config it was
// trained with, summary.json, and curve.jsonl, the learning curve thinned to
// at most --curve-points status rows of the fields a results page plots.

#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>
#include <vector>

#include "cli/commands.h"
#include "util/atomic_file.h"
#include "util/input_error.h"
#include "util/json_reader.h"
#include "util/json_writer.h"

#ifdef GRAPHPROX_WITH_TORCH
#include "model/policy_file.h"
#include "model/policy_weights.h"
#endif

namespace gp::cli {
namespace {

namespace fs = std::filesystem;

struct PackageArgs {
  std::string run_dir, out;
  int curve_points = 200;
  std::string policy_mode = "sample";
  double policy_temperature = 1.0;
  std::string policy_order;  // empty: the order the network was trained with (trained_decoding)
};

#ifdef GRAPHPROX_WITH_TORCH
PolicyDecoding recorded_decoding(const PackageArgs& a, const graphprox::proto::PolicyWeights& w) {
  PolicyDecoding d = trained_decoding(weights_spec(w));
  d.mode = a.policy_mode;
  d.temperature = a.policy_temperature;
  if (!a.policy_order.empty()) d.order = a.policy_order;
  try {
    validate(d, weights_spec(w));
  } catch (const std::invalid_argument& e) {
    throw InputError("--policy-order", 0, e.what());
  }
  return d;
}
#endif

// The run's policy file, loaded (and so checked) and written again recording
// the decoding; returns the order it records.
std::string package_policy(const PackageArgs& a, const fs::path& from, const fs::path& to) {
#ifdef GRAPHPROX_WITH_TORCH
  const PolicyFile file = load_policy_file(from.string());
  const PolicyDecoding decoding = recorded_decoding(a, file.weights);
  save_policy_file(to.string(), file.weights, file.probe, decoding);
  return decoding.order;
#else
  (void)a;
  (void)to;
  throw InputError(from.string(), 0,
                   "package rewrites the policy file: this build has no LibTorch "
                   "(GRAPHPROX_WITH_TORCH=OFF)");
#endif
}

// `episodes` tells `graphprox plot` which rows have episode metrics (0 before
// any episode ended); curve files written before it was kept lack it.
const char* const kCurveFields[] = {
    "env_steps",          "wall_s",        "policy_version",  "success_rate",   "all_success_rate",
    "makespan",           "collisions",    "avg_path_length", "episode_return", "episodes",
    "policy_loss",        "value_loss",    "entropy",         "approx_kl",      "clip_fraction",
    "explained_variance", "samples_per_s", "throughput",      "walled_off"};

// The status rows of metrics.jsonl after the first update, thinned evenly.
std::string thin_curve(const fs::path& metrics, int points) {
  std::ifstream in(metrics);
  if (!in) throw InputError(metrics.string(), 0, "cannot open the metrics log");
  std::vector<Json> rows;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.empty()) continue;
    try {
      Json row = parse_json(line);
      if (row.has("updates") && row["updates"].number > 0) rows.push_back(std::move(row));
    } catch (const JsonError& e) {
      throw InputError(metrics.string(), line_no, e.what());
    }
  }
  if (rows.empty()) throw InputError(metrics.string(), 0, "holds no status after an update");
  std::string out;
  const size_t n = rows.size(), keep = std::min<size_t>(n, static_cast<size_t>(points));
  for (size_t k = 0; k < keep; ++k) {
    // Evenly spaced, always ending with the last row.
    const size_t i = keep == 1 ? n - 1 : k * (n - 1) / (keep - 1);
    JsonWriter w(0);  // one row per line
    w.begin_object();
    for (const char* f : kCurveFields) {
      if (rows[i].has(f)) w.key(f).value(rows[i][f].number);
    }
    w.end_object();
    out += w.str() + "\n";
  }
  return out;
}

int run_package(const PackageArgs& a) {
  const fs::path run(a.run_dir), out(a.out);
  for (const char* f : {"policy.pt", "config.textproto", "summary.json", "metrics.jsonl"}) {
    if (!fs::exists(run / f)) {
      throw InputError((run / f).string(), 0,
                       "missing: package takes a run that finished (the learner writes it)");
    }
  }
  const std::string summary = read_file((run / "summary.json").string());
  try {
    parse_json(summary);
  } catch (const JsonError& e) {
    throw InputError((run / "summary.json").string(), 0, e.what());
  }
  const std::string curve = thin_curve(run / "metrics.jsonl", a.curve_points);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError(a.out, 0, "cannot create: " + ec.message());
  const std::string order = package_policy(a, run / "policy.pt", out / "policy.pt");
  write_file_atomically((out / "config.textproto").string(),
                        read_file((run / "config.textproto").string()));
  write_file_atomically((out / "summary.json").string(), summary);
  write_file_atomically((out / "curve.jsonl").string(), curve);
  std::cout << "packaged " << a.run_dir << " into " << a.out << " (policy decoding " << order << " "
            << a.policy_mode;
  if (a.policy_mode == "sample") std::cout << " at temperature " << a.policy_temperature;
  std::cout << ")\n";
  return 0;
}

}  // namespace

Action add_package_command(CLI::App& app) {
  auto args = std::make_shared<PackageArgs>();
  CLI::App* cmd = app.add_subcommand(
      "package", "A finished run's policy, config, summary and thinned learning curve, to commit");
  cmd->add_option("--run-dir", args->run_dir, "The run's folder")->required();
  cmd->add_option("--out", args->out, "Folder to write (created)")->required();
  cmd->add_option("--curve-points", args->curve_points, "Status rows kept (default 200)")
      ->check(CLI::Range(2, 100000));
  cmd->add_option("--policy-mode", args->policy_mode,
                  "Decoding the policy file records for eval, plan and render: sample (default) "
                  "or argmax")
      ->check(CLI::IsMember({"sample", "argmax"}));
  cmd->add_option("--policy-temperature", args->policy_temperature,
                  "Sampling temperature it records (default 1)")
      ->check(CLI::Range(0.01, 100.0));
  cmd->add_option(
         "--policy-order", args->policy_order,
         "Order it records: simultaneous, ranked or reserved (default: the order the network "
         "was trained with: reserved with model.graphprox.reserved_intents, ranked with "
         "ranked_intents alone, else simultaneous)")
      ->check(CLI::IsMember({"simultaneous", "ranked", "reserved"}));
  return [args] { return run_package(*args); };
}

}  // namespace gp::cli
