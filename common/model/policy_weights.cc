#include "model/policy_weights.h"

#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "model/graphprox_net.h"
#include "model/make_model.h"
#include "model/mappo_cnn.h"
#include "modelspec/model_proto.h"

namespace gp {
namespace {

using graphprox::proto::ModelConfig;
using graphprox::proto::NamedTensor;
using graphprox::proto::PolicyWeights;

// Parameters and buffers by name, in the module's order.
std::vector<std::pair<std::string, torch::Tensor>> named_state(torch::nn::Module& net) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& p : net.named_parameters()) out.emplace_back(p.key(), p.value());
  for (const auto& b : net.named_buffers()) out.emplace_back(b.key(), b.value());
  return out;
}

// Appends `value` to the message as a float32 tensor named `name`.
void add_tensor(PolicyWeights& w, const std::string& name, const torch::Tensor& value) {
  const torch::Tensor t = value.detach().to(torch::kFloat32).contiguous().cpu();
  NamedTensor* out = w.add_tensors();
  out->set_name(name);
  for (int64_t d : t.sizes()) out->add_shape(d);
  out->set_data(t.data_ptr(), static_cast<size_t>(t.numel()) * sizeof(float));
}

std::string shape_string(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

// Throws WeightsError unless `net` is the network `spec` describes.
void check_network(ActorCriticImpl& net, const ModelSpec& spec) {
  bool same = false;
  if (spec.kind == ModelKind::kGraphProx) {
    const auto* g = dynamic_cast<const GraphProxNetImpl*>(&net);
    same = g && g->config() == spec.graphprox;
  } else {
    const auto* m = dynamic_cast<const MappoCnnImpl*>(&net);
    same = m && m->config() == spec.mappo_cnn;
  }
  if (!same) {
    throw WeightsError(std::string("the network is not the ") + to_string(spec.kind) +
                       " network its spec describes");
  }
}

// The message's network and features as a ModelConfig, the form
// model_spec_from_proto reads.
ModelConfig model_config_of(const PolicyWeights& w) {
  ModelConfig m;
  switch (w.network_case()) {
    case PolicyWeights::kModel:
      *m.mutable_graphprox() = w.model();
      break;
    case PolicyWeights::kMappoCnn:
      *m.mutable_mappo_cnn() = w.mappo_cnn();
      break;
    case PolicyWeights::NETWORK_NOT_SET:
      throw WeightsError("the message names no network (model or mappo_cnn)");
  }
  if (w.has_features()) *m.mutable_features() = w.features();
  return m;
}

}  // namespace

PolicyWeights to_weights(ActorCriticImpl& net, const ModelSpec& spec, uint64_t version) {
  check_network(net, spec);
  PolicyWeights w;
  w.set_version(version);
  if (spec.kind == ModelKind::kGraphProx) {
    *w.mutable_model() = to_proto(spec.graphprox);
  } else {
    *w.mutable_mappo_cnn() = to_proto(spec.mappo_cnn);
  }
  *w.mutable_features() = to_proto(spec.features);
  for (const auto& [name, value] : named_state(net)) add_tensor(w, name, value);
  return w;
}

ModelSpec weights_spec(const PolicyWeights& w) {
  try {
    return model_spec_from_proto(model_config_of(w), MissingFields::kReject);
  } catch (const ModelSpecError& e) {
    // Field 2 of PolicyWeights, the GraphProx settings, is named `model`.
    std::string field = e.field();
    if (field.rfind("graphprox.", 0) == 0) field.replace(0, 9, "model");
    throw WeightsError("model settings: " + field + ": " + e.reason());
  }
}

void load_network_weights(const PolicyWeights& w, const ModelSpec& spec, ActorCriticImpl& net) {
  PolicyWeights with_features = w;
  *with_features.mutable_features() = to_proto(spec.features);
  const ModelSpec theirs = weights_spec(w);
  const bool both_graphprox =
      spec.kind == ModelKind::kGraphProx && theirs.kind == ModelKind::kGraphProx;
  const int their_rounds = theirs.graphprox.intent_rounds, rounds = spec.graphprox.intent_rounds;
  if (both_graphprox && rounds > 0 && their_rounds != rounds) {
    with_features.mutable_model()->set_intent_rounds(static_cast<uint32_t>(rounds));
    // The intent layers keep `net`'s initial values; their last layer is 0,
    // so the network starts as the one the message holds. With rounds on
    // both sides the rounds share one set of layers, which loads as it is.
    if (their_rounds == 0) {
      for (const auto& [name, value] : named_state(net))
        if (name.rfind("intent.", 0) == 0) add_tensor(with_features, name, value);
    }
  }
  // Ranked and reserved intents change how the same layers are read, not
  // which there are.
  if (both_graphprox && rounds > 0) {
    with_features.mutable_model()->set_ranked_intents(spec.graphprox.ranked_intents);
    with_features.mutable_model()->set_reserved_intents(spec.graphprox.reserved_intents);
  }
  load_weights(with_features, spec, net);
}

void load_weights(const PolicyWeights& w, const ModelSpec& spec, ActorCriticImpl& net) {
  const ModelSpec theirs = weights_spec(w);
  if (theirs.kind != spec.kind) {
    throw WeightsError(std::string("the message holds a ") + to_string(theirs.kind) +
                       " network, this one is " + to_string(spec.kind));
  }
  if (theirs != spec) throw WeightsError("model settings differ from this network's");
  check_network(net, spec);
  std::map<std::string, const NamedTensor*> by_name;
  for (const NamedTensor& t : w.tensors()) {
    if (!by_name.emplace(t.name(), &t).second)
      throw WeightsError("tensor '" + t.name() + "' appears twice");
  }
  const auto state = named_state(net);
  if (by_name.size() != state.size()) {
    throw WeightsError("message has " + std::to_string(by_name.size()) + " tensors, the network " +
                       std::to_string(state.size()));
  }
  // Check everything before changing anything.
  for (const auto& [name, value] : state) {
    const auto it = by_name.find(name);
    if (it == by_name.end()) throw WeightsError("tensor '" + name + "' is missing");
    const NamedTensor& t = *it->second;
    const std::vector<int64_t> shape(t.shape().begin(), t.shape().end());
    if (shape != value.sizes().vec()) {
      throw WeightsError("tensor '" + name + "' has shape " + shape_string(shape) + ", expected " +
                         shape_string(value.sizes().vec()));
    }
    if (t.data().size() != static_cast<size_t>(value.numel()) * sizeof(float)) {
      throw WeightsError("tensor '" + name + "' has " + std::to_string(t.data().size()) +
                         " bytes, expected " + std::to_string(value.numel() * sizeof(float)));
    }
    const size_t n = static_cast<size_t>(value.numel());
    for (size_t i = 0; i < n; ++i) {
      float f;
      std::memcpy(&f, t.data().data() + i * sizeof(float), sizeof f);
      if (!std::isfinite(f)) throw WeightsError("tensor '" + name + "' holds a non-finite value");
    }
  }
  torch::NoGradGuard no_grad;
  for (const auto& [name, value] : state) {
    const std::string& bytes = by_name.at(name)->data();
    auto dst = value.contiguous();
    std::memcpy(dst.data_ptr(), bytes.data(), bytes.size());
    if (!dst.is_same(value)) value.copy_(dst);
  }
}

int64_t state_size(const ModelSpec& spec) {
  // Linear in -> out with bias; MLP in -> h -> h -> out (model/layers.h).
  const auto linear = [](int64_t in, int64_t out) { return in * out + out; };
  const auto mlp = [&](int64_t in, int64_t h, int64_t out) {
    return linear(in, h) + linear(h, h) + linear(h, out);
  };
  const auto conv3x3 = [](int64_t in, int64_t out) { return out * in * 9 + out; };
  if (spec.kind == ModelKind::kMappoCnn) {
    const MappoCnnConfig& m = spec.mappo_cnn;
    const int64_t k = m.channels, side = 2 * m.window_radius + 1 - 2 * m.conv_layers;
    return conv3x3(m.node_channels + 1, k) + (m.conv_layers - 1) * conv3x3(k, k) +
           mlp(k * side * side + m.robot_features, m.hidden, kNumActions) +
           conv3x3(m.node_channels, k) + (m.critic_conv_layers - 1) * conv3x3(k, k) +
           mlp(2 * k + m.robot_features, m.hidden, 1);
  }
  const GraphProxConfig& g = spec.graphprox;
  const int64_t f = g.width, side = 2 * g.actor_radius + 1;
  const int64_t layer = g.update == MessageUpdate::kLinear ? linear(f, f) + f * f
                                                           : 2 * (3 * f * f + 3 * f);  // GRUCell
  const int64_t critic_in = g.critic == CriticKind::kPerRobot ? 3 * f + g.robot_features : 2 * f;
  return linear(g.node_channels, f) + g.layers * layer +
         mlp(side * side * f + g.robot_features, g.hidden, kNumActions) +
         mlp(critic_in, g.hidden, 1) +
         (g.intent_rounds > 0
              ? mlp(2 * side * side + kNumActions + f + g.robot_features, g.hidden, kNumActions)
              : 0);
}

LoadedModel model_from_weights(const PolicyWeights& w) {
  LoadedModel out;
  out.spec = weights_spec(w);
  uint64_t held = 0;
  for (const NamedTensor& t : w.tensors()) held += t.data().size() / sizeof(float);
  const int64_t need = state_size(out.spec);
  if (held != static_cast<uint64_t>(need)) {
    throw WeightsError("the message's tensors hold " + std::to_string(held) + " values, the " +
                       to_string(out.spec.kind) + " network it names has " + std::to_string(need));
  }
  out.net = make_model(out.spec);
  load_weights(w, out.spec, *out.net);
  return out;
}

LoadedModel model_from_weights(const PolicyWeights& w, const ModelSpec& expected) {
  if (weights_spec(w) != expected) throw WeightsError("the learner trains another model");
  return model_from_weights(w);
}

}  // namespace gp
