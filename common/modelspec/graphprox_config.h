#pragma once
// The GraphProx network's hyper-parameters, as plain data without LibTorch (the
// config file and the PolicyWeights message carry the same fields). Defaults
// next to the component. See model/graphprox_net.h for the network these build.

#include <string>

#include "features/feature_batch.h"

namespace gp {

inline constexpr int kMaxIntentRounds = 4;

// How a message-passing layer combines a node's embedding with the mean of its
// neighbours' (m_i = mean_{j in N(i)} h_j):
//   kLinear  h'_i = relu(W_self h_i + W_nbr m_i)
//   kGru     h'_i = GRUCell(input = m_i, hidden = h_i)
enum class MessageUpdate { kLinear, kGru };

// Critic output: kPerRobot gives one value per robot from the graph readout and
// that robot's own embedding (MAPPO's agent-specific global state); kTeam one
// value per scene from the readout alone, broadcast to every robot.
enum class CriticKind { kPerRobot, kTeam };

struct GraphProxConfig {
  // C of the FeatureBatch: kNumBaseNodeChannels, + kNumDirectionChannels with
  // FeatureSpec::direction_channels, + 1 with FeatureSpec::priority.
  int node_channels = kNumBaseNodeChannels;
  // R of the FeatureBatch: kNumRobotFeatures, + 1 with FeatureSpec::priority.
  // Derived from the features where the spec is built (no proto field).
  int robot_features = kNumRobotFeatures;
  int layers = 3;        // K message-passing layers (>= 0)
  int width = 32;        // embedding width of every node (>= 1)
  int actor_radius = 2;  // r: the actor reads the (2r+1)^2 window around its cell (>= 0)
  int hidden = 64;       // width of the actor and critic MLPs' hidden layers (>= 1)
  MessageUpdate update = MessageUpdate::kLinear;
  CriticKind critic = CriticKind::kPerRobot;
  // Aggregation is the neighbour mean; no other is implemented.
  std::string aggregation = "mean";
  // Rounds of intent exchange after the actor's first decision (0..4): each
  // round reads the move distributions of the robots around it and adds a
  // correction to its logits (model/graphprox_net.h). Needs the priority
  // robot features, which say who outranks whom.
  int intent_rounds = 0;
  // The last round reads the chosen moves of the robots that outrank each
  // robot (ranked decoding, model/actor_critic.h): how the actors sample and
  // the learner scores moves. Needs intent_rounds > 0.
  bool ranked_intents = false;
  // With ranked_intents: the last round masks the moves reserved by the
  // robots above (ModelInputs::reserve); how the actors sample and the
  // learner scores moves.
  bool reserved_intents = false;
};

// Throws std::invalid_argument naming the offending field.
void validate(const GraphProxConfig& config);

bool operator==(const GraphProxConfig& a, const GraphProxConfig& b);
inline bool operator!=(const GraphProxConfig& a, const GraphProxConfig& b) { return !(a == b); }

// "linear" / "gru", "per_robot" / "team"; the parsers throw
// std::invalid_argument for any other name.
const char* to_string(MessageUpdate update);
const char* to_string(CriticKind critic);
MessageUpdate parse_message_update(const std::string& name);
CriticKind parse_critic_kind(const std::string& name);

}  // namespace gp
