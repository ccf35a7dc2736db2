#include "policy/export_policy.h"

#include "features/featuriser.h"
#include "model/policy_file.h"
#include "model/policy_weights.h"
#include "sim/vec_sim.h"

namespace gp {

void export_policy(const RunSetup& setup, const ModelSpec& spec, ActorCriticImpl& net,
                   uint64_t version, const std::string& path, int probe_envs,
                   const std::optional<PolicyDecoding>& decoding) {
  Featuriser featuriser(setup.map, spec.features);
  VecSim sims(setup.map, setup.sim, setup.make_tasks(setup.seed), probe_envs, setup.seed);
  sims.reset();
  FeatureBatch batch;
  featuriser.featurise(sims, batch);
  const PolicyProbe probe = make_probe(net, wrap_inputs(batch, featuriser.map_tensors()));
  save_policy_file(path, to_weights(net, spec, version), probe,
                   decoding.value_or(trained_decoding(spec)));
}

}  // namespace gp
