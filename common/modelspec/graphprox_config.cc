#include "modelspec/graphprox_config.h"

#include <stdexcept>
#include <string>

namespace gp {

void validate(const GraphProxConfig& config) {
  if (config.node_channels < 1)
    throw std::invalid_argument("GraphProxConfig.node_channels must be >= 1");
  if (config.robot_features < 1)
    throw std::invalid_argument("GraphProxConfig.robot_features must be >= 1");
  if (config.layers < 0) throw std::invalid_argument("GraphProxConfig.layers must be >= 0");
  if (config.width < 1) throw std::invalid_argument("GraphProxConfig.width must be >= 1");
  if (config.actor_radius < 0)
    throw std::invalid_argument("GraphProxConfig.actor_radius must be >= 0");
  if (config.hidden < 1) throw std::invalid_argument("GraphProxConfig.hidden must be >= 1");
  if (config.intent_rounds < 0 || config.intent_rounds > kMaxIntentRounds)
    throw std::invalid_argument("GraphProxConfig.intent_rounds must be in 0.." +
                                std::to_string(kMaxIntentRounds));
  if (config.intent_rounds > 0 && config.robot_features < kRobotTie + 1)
    throw std::invalid_argument(
        "GraphProxConfig.intent_rounds needs the priority robot features (features.priority): "
        "they say which robots outrank which");
  if (config.ranked_intents && config.intent_rounds == 0)
    throw std::invalid_argument("GraphProxConfig.ranked_intents needs intent_rounds > 0");
  if (config.reserved_intents && !config.ranked_intents)
    throw std::invalid_argument("GraphProxConfig.reserved_intents needs ranked_intents");
  if (config.aggregation != "mean")
    throw std::invalid_argument("GraphProxConfig.aggregation must be \"mean\", got \"" +
                                config.aggregation + "\"");
}

bool operator==(const GraphProxConfig& a, const GraphProxConfig& b) {
  return a.node_channels == b.node_channels && a.robot_features == b.robot_features &&
         a.layers == b.layers && a.width == b.width && a.actor_radius == b.actor_radius &&
         a.hidden == b.hidden && a.update == b.update && a.critic == b.critic &&
         a.aggregation == b.aggregation && a.intent_rounds == b.intent_rounds &&
         a.ranked_intents == b.ranked_intents && a.reserved_intents == b.reserved_intents;
}

const char* to_string(MessageUpdate update) {
  return update == MessageUpdate::kGru ? "gru" : "linear";
}

const char* to_string(CriticKind critic) {
  return critic == CriticKind::kTeam ? "team" : "per_robot";
}

MessageUpdate parse_message_update(const std::string& name) {
  if (name == "linear") return MessageUpdate::kLinear;
  if (name == "gru") return MessageUpdate::kGru;
  throw std::invalid_argument("unknown message update \"" + name + "\" (linear, gru)");
}

CriticKind parse_critic_kind(const std::string& name) {
  if (name == "per_robot") return CriticKind::kPerRobot;
  if (name == "team") return CriticKind::kTeam;
  throw std::invalid_argument("unknown critic \"" + name + "\" (per_robot, team)");
}

}  // namespace gp
