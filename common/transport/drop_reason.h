#pragma once
// The refusal vocabulary: why a message from the wire was dropped after it
// passed the transport's checks (those are ReceiveEvent, receive_counters.h).
// The names are the keys of Status.dropped and Heartbeat.dropped (proto map
// keys cannot be enums), of the checkpoint's counts and of the JSON files
// written from them; docs/design.md, "The refusal vocabulary", says what
// each means. Each refusal is counted once, by the component that refuses:
//   ChunkValidator  map_hash .. episode_end    ChunkIngest  future
//   IngestQueue     queue_full, at_shutdown    TrainingLoop stale
//   the actor       weights_model, weights_invalid

#include <cstdint>
#include <map>
#include <string>

#include "transport/receive_counters.h"

namespace gp {

enum class DropReason {
  kMapHash,         // chunk of another floor
  kModelHash,       // chunk of another network or features
  kRobots,          // chunk with another robot count
  kOversize,        // chunk with more steps than actor.chunk_steps (or none)
  kSize,            // an array of the wrong length
  kNode,            // a position or goal that is not a node of the map
  kFlag,            // a done flag other than 0/1
  kNonFinite,       // a NaN/infinite number, or a log-probability above 0
  kAction,          // an action outside 0..4
  kEpisodeEnd,      // episode ends out of order, or a bad final state
  kFuture,          // a policy version the learner never published
  kQueueFull,       // the oldest queued chunk, pushed out by a new one
  kStale,           // older than ppo.max_policy_lag at training time
  kAtShutdown,      // still queued when the run ended
  kWeightsModel,    // weights of another model spec (actor)
  kWeightsInvalid,  // weights that do not load (actor)
};
inline constexpr int kDropReasons = 16;

// "map_hash", "model_hash", "robots", "oversize", "size", "node", "flag",
// "non_finite", "action", "episode_end", "future", "queue_full", "stale",
// "at_shutdown", "weights_model", "weights_invalid".
const char* drop_reason_name(DropReason reason);

// A transport check's key in the dropped counts: "transport_" + its name.
inline constexpr char kTransportDropPrefix[] = "transport_";
std::string transport_drop_name(transport::ReceiveEvent event);
bool is_transport_drop(const std::string& name);
// Adds a node's reader counts (DdsNode::counters()) under their transport
// names: every event but accepted, non-zero ones only.
template <class Map>
void add_transport_drops(const std::map<std::string, uint64_t>& counters, Map& out) {
  const std::string accepted = transport::receive_event_name(transport::ReceiveEvent::kAccepted);
  for (const auto& [name, n] : counters)
    if (name != accepted && n) out[kTransportDropPrefix + name] += n;
}

// Counts by reason. Thread-safe: one thread counts, any thread reads.
class DropCounts : public transport::EventCounts<DropReason, kDropReasons> {
 public:
  // Adds the non-zero counts by name into `out` (a std::map or a proto map).
  template <class Map>
  void add_to(Map& out) const {
    for (int i = 0; i < kDropReasons; ++i) {
      const auto reason = static_cast<DropReason>(i);
      if (const uint64_t n = get(reason)) out[drop_reason_name(reason)] += n;
    }
  }
};

}  // namespace gp
