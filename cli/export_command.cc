// graphprox export: the policy as one file stock PyTorch reads (see
// model/policy_file.h), with a probe for checking a re-implementation.

#include <spdlog/spdlog.h>

#include <fstream>
#include <iostream>

#include "cli/commands.h"
#include "config/run_config.h"
#include "features/featuriser.h"
#include "model/graphprox_net.h"
#include "model/make_model.h"
#include "model/policy_file.h"
#include "model/policy_weights.h"
#include "sim/vec_sim.h"
#include "util/input_error.h"

namespace gp::cli {
namespace {

struct ExportArgs {
  std::string config, from, out;
  int probe_envs = 2;
};

// Where the weights come from: a policy file (re-export) or, without --from,
// a freshly initialised network of the config's model, seeded by its seed.
graphprox::proto::PolicyWeights source_weights(const ExportArgs& a, const RunSetup& setup) {
  if (!a.from.empty()) return load_policy_file(a.from).weights;
  torch::manual_seed(setup.seed);
  const ActorCritic net = make_model(setup.model);
  return to_weights(*net, setup.model, 0);
}

int run_export(const ExportArgs& a) {
  const RunSetup setup = load_run_config(a.config);
  const graphprox::proto::PolicyWeights weights = source_weights(a, setup);
  LoadedModel loaded;
  try {
    loaded = model_from_weights(weights);
  } catch (const WeightsError& e) {
    throw InputError(a.from, 0, e.what());
  }
  const ActorCritic& net = loaded.net;
  Featuriser featuriser(setup.map, loaded.spec.features);

  // The probe: the first scenes of the config's tasks.
  VecSim sims(setup.map, setup.sim, setup.make_tasks(setup.seed), a.probe_envs, setup.seed);
  sims.reset();
  FeatureBatch batch;
  featuriser.featurise(sims, batch);
  const PolicyProbe probe = make_probe(*net, wrap_inputs(batch, featuriser.map_tensors()));

  try {
    save_policy_file(a.out, weights, probe);
  } catch (const std::runtime_error& e) {
    throw InputError(a.out, 0, e.what());
  }
  std::cout << "wrote " << a.out << ": " << to_string(loaded.spec.kind) << " model, version "
            << weights.version() << ", " << parameter_count(*net) << " parameters, probe of "
            << a.probe_envs << " scenes x " << setup.robots << " robots on " << setup.map->width()
            << "x" << setup.map->height() << "\n";
  return 0;
}

}  // namespace

Action add_export_command(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand(
      "export", "Write a policy as one file PyTorch reads (torch.load), with a probe");
  cmd->add_option("--config", args->config, "Run configuration (.textproto)")->required();
  cmd->add_option("--from", args->from,
                  "Policy file to re-export (default: a freshly initialised network)");
  cmd->add_option("--out", args->out, "Output policy file")->required();
  cmd->add_option("--probe-envs", args->probe_envs, "Scenes in the probe")
      ->check(CLI::Range(1, 64));
  return [args] { return run_export(*args); };
}

}  // namespace gp::cli
