// graphprox export: the policy as one file stock PyTorch reads (see
// model/policy_file.h), with a probe for checking a re-implementation, and
// beside it the plain state dict and metadata current PyTorch loads by
// default (model/plain_policy.h). --from takes a policy file or a learner
// checkpoint.

#include <spdlog/spdlog.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "cli/commands.h"
#include "config/run_config.h"
#include "features/featuriser.h"
#include "model/make_model.h"
#include "model/plain_policy.h"
#include "model/policy_source.h"
#include "model/policy_weights.h"
#include "policy/export_policy.h"
#include "util/input_error.h"

namespace gp::cli {
namespace {

struct ExportArgs {
  std::string config, from, out;
  int probe_envs = 2;
  std::string policy_mode;
  double policy_temperature = 1.0;
  std::string policy_order;
  std::string hold_release;
  std::string joint_arrivals;
};

// Where the weights come from: a policy file (re-export) or checkpoint, or,
// without --from, a freshly initialised network of the config's model,
// seeded by its seed.
PolicySource source_policy(const ExportArgs& a, const RunSetup& setup) {
  if (!a.from.empty()) return load_policy_source(a.from);
  PolicySource out;
  torch::manual_seed(setup.seed);
  out.model.spec = setup.model;
  out.model.net = make_model(setup.model);
  out.weights = to_weights(*out.model.net, setup.model, 0);
  return out;
}

// <stem>.state_dict.pt and <stem>.json beside OUT (OUT without ".pt").
std::string beside(const std::string& out, const std::string& suffix) {
  const std::string pt = ".pt";
  const bool has_pt =
      out.size() > pt.size() && out.compare(out.size() - pt.size(), pt.size(), pt) == 0;
  return (has_pt ? out.substr(0, out.size() - pt.size()) : out) + suffix;
}

int run_export(const ExportArgs& a, const CLI::App& cmd) {
  const RunSetup setup = load_run_config(a.config);
  PolicySource source = source_policy(a, setup);
  if (cmd.count("--hold-release") || cmd.count("--joint-arrivals")) {
    // Only the action mask and the moves chosen read them, so the weights and
    // the probe stay valid.
    FeatureSpec& f = source.model.spec.features;
    if (cmd.count("--hold-release")) {
      f.hold_release_in_the_way = a.hold_release == "in-the-way";
      f.hold_release_when_trapped = a.hold_release == "trapped";
      if (a.hold_release == "none") f.hold_patience = f.hold_protected_stall = 0;
    }
    if (cmd.count("--joint-arrivals")) f.hold_joint_arrivals = a.joint_arrivals == "hold";
    if (const auto conflict = feature_conflict(f))
      throw InputError(
          conflict->field == "hold_joint_arrivals" ? "--joint-arrivals" : "--hold-release", 0,
          "model.features." + conflict->field + " " + conflict->reason);
    source.weights = to_weights(*source.model.net, source.model.spec, source.weights.version());
  }
  // The recorded decoding: the flags', else the source file's, else the one
  // the network trains with.
  PolicyDecoding decoding = source.decoding.value_or(trained_decoding(source.model.spec));
  if (cmd.count("--policy-mode")) decoding.mode = a.policy_mode;
  if (cmd.count("--policy-temperature")) decoding.temperature = a.policy_temperature;
  if (cmd.count("--policy-order")) decoding.order = a.policy_order;
  try {
    validate(decoding, source.model.spec);
  } catch (const std::invalid_argument& e) {
    throw InputError("--policy-order", 0, e.what());
  }
  const std::string state_dict = beside(a.out, ".state_dict.pt"), metadata = beside(a.out, ".json");
  try {
    export_policy(setup, source.model.spec, *source.model.net, source.weights.version(), a.out,
                  a.probe_envs, decoding);
  } catch (const std::runtime_error& e) {
    throw InputError(a.out, 0, e.what());
  }
  try {
    save_state_dict_file(state_dict, source.weights);
    save_policy_metadata(metadata, source.weights, decoding,
                         std::filesystem::path(state_dict).filename().string());
  } catch (const std::runtime_error& e) {
    throw InputError(state_dict, 0, e.what());
  }
  std::cout << "wrote " << a.out << ": " << to_string(source.model.spec.kind) << " model, version "
            << source.weights.version() << ", " << parameter_count(*source.model.net)
            << " parameters, probe of " << a.probe_envs << " scenes x " << setup.robots
            << " robots on " << setup.map->width() << "x" << setup.map->height() << ", decoding "
            << decoding.mode;
  if (decoding.mode == "sample") std::cout << " at temperature " << decoding.temperature;
  std::cout << "\nwrote " << state_dict << " (torch.load(path, weights_only=True)) and " << metadata
            << "\n";
  return 0;
}

}  // namespace

Action add_export_command(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Write a policy as one file PyTorch reads (torch.load), with a probe");
  cmd->add_option("--config", args->config, "Run configuration (.textproto)")->required();
  cmd->add_option("--from", args->from,
                  "Policy file or learner checkpoint (checkpoint-*.pb) to export (default: a "
                  "freshly initialised network)");
  cmd->add_option("--out", args->out,
                  "Output policy file; also writes <OUT minus .pt>.state_dict.pt and .json")
      ->required();
  cmd->add_option("--probe-envs", args->probe_envs, "Scenes in the probe")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--policy-mode", args->policy_mode,
                  "Decoding to record: sample or argmax (default: --from's, else sample)")
      ->check(CLI::IsMember({"sample", "argmax"}));
  cmd->add_option("--policy-temperature", args->policy_temperature,
                  "Sampling temperature to record (default: --from's, else 1)")
      ->check(CLI::Range(0.01, 100.0));
  cmd->add_option(
         "--policy-order", args->policy_order,
         "Order to record: simultaneous, ranked or reserved (default: --from's, else the order "
         "the network was trained with: reserved with model.graphprox.reserved_intents, "
         "ranked with ranked_intents alone, else simultaneous)")
      ->check(CLI::IsMember({"simultaneous", "ranked", "reserved"}));
  cmd->add_option("--hold-release", args->hold_release,
                  "Which holds on unsafe goals the policy's hold limits let go: any, only "
                  "in-the-way (a held robot every route of the robot it protects passes; "
                  "model.features.hold_release_in_the_way), only trapped (a held robot with no "
                  "move left but onto its goal; model.features.hold_release_when_trapped), or "
                  "none (the limits set to 0: held as long as PIBT holds them) (default: --from's)")
      ->check(CLI::IsMember({"any", "in-the-way", "trapped", "none"}));
  cmd->add_option("--joint-arrivals", args->joint_arrivals,
                  "Robots whose arrival on their goals, together with the arrivals chosen before "
                  "them in the same step, would wall another robot off: hold them back "
                  "(model.features.hold_joint_arrivals) or let them arrive (default: --from's)")
      ->check(CLI::IsMember({"hold", "allow"}));
  return [args, cmd] { return run_export(*args, *cmd); };
}

}  // namespace gp::cli
