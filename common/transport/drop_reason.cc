#include "transport/drop_reason.h"

namespace gp {

const char* drop_reason_name(DropReason reason) {
  switch (reason) {
    case DropReason::kMapHash:
      return "map_hash";
    case DropReason::kModelHash:
      return "model_hash";
    case DropReason::kRobots:
      return "robots";
    case DropReason::kOversize:
      return "oversize";
    case DropReason::kSize:
      return "size";
    case DropReason::kNode:
      return "node";
    case DropReason::kFlag:
      return "flag";
    case DropReason::kNonFinite:
      return "non_finite";
    case DropReason::kAction:
      return "action";
    case DropReason::kEpisodeEnd:
      return "episode_end";
    case DropReason::kFuture:
      return "future";
    case DropReason::kQueueFull:
      return "queue_full";
    case DropReason::kStale:
      return "stale";
    case DropReason::kAtShutdown:
      return "at_shutdown";
    case DropReason::kWeightsModel:
      return "weights_model";
    case DropReason::kWeightsInvalid:
      return "weights_invalid";
  }
  return "?";
}

std::string transport_drop_name(transport::ReceiveEvent event) {
  return kTransportDropPrefix + std::string(transport::receive_event_name(event));
}

bool is_transport_drop(const std::string& name) { return name.rfind(kTransportDropPrefix, 0) == 0; }

}  // namespace gp
