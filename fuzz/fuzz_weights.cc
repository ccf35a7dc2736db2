// Policy weights off the wire: bytes -> PolicyWeights -> what an actor runs
// on received weights (actor/actor_service.cc): model_from_weights against
// the run's network, for two actors with tiny networks of each kind.
// WeightsError is the documented rejection.

#include <cstdint>

#include "fuzz_setting.h"
#include "model/policy_weights.h"
#include "wire.pb.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  gp::fuzz::silence_protobuf_logs();
  static const std::vector<gp::ModelSpec> specs = gp::fuzz::actor_specs();
  graphprox::proto::PolicyWeights weights;
  if (!weights.ParseFromArray(data, static_cast<int>(size))) return 0;
  for (const gp::ModelSpec& spec : specs) {
    try {
      const gp::LoadedModel model = gp::model_from_weights(weights, spec);
    } catch (const gp::WeightsError&) {
    }
  }
  return 0;
}
