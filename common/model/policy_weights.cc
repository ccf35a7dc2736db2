#include "model/policy_weights.h"

#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <vector>

namespace gp {
namespace {

using graphprox::proto::GraphProxModel;
using graphprox::proto::NamedTensor;
using graphprox::proto::PolicyWeights;

// Parameters and buffers by name, in the module's order.
std::vector<std::pair<std::string, torch::Tensor>> named_state(GraphProxNet& net) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& p : net->named_parameters()) out.emplace_back(p.key(), p.value());
  for (const auto& b : net->named_buffers()) out.emplace_back(b.key(), b.value());
  return out;
}

std::string shape_string(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

bool same_config(const GraphProxConfig& a, const GraphProxConfig& b) {
  return a.node_channels == b.node_channels && a.layers == b.layers && a.width == b.width &&
         a.actor_radius == b.actor_radius && a.hidden == b.hidden && a.update == b.update &&
         a.critic == b.critic && a.aggregation == b.aggregation;
}

}  // namespace

GraphProxModel to_proto(const GraphProxConfig& c) {
  GraphProxModel m;
  m.set_node_channels(static_cast<uint32_t>(c.node_channels));
  m.set_layers(static_cast<uint32_t>(c.layers));
  m.set_width(static_cast<uint32_t>(c.width));
  m.set_actor_radius(static_cast<uint32_t>(c.actor_radius));
  m.set_hidden(static_cast<uint32_t>(c.hidden));
  m.set_update(to_string(c.update));
  m.set_critic(to_string(c.critic));
  m.set_aggregation(c.aggregation);
  return m;
}

GraphProxConfig from_proto(const GraphProxModel& m) {
  const auto bounded = [](uint32_t v, const char* field) {
    if (v > 4096)
      throw WeightsError(std::string("model.") + field + " out of range: " + std::to_string(v));
    return static_cast<int>(v);
  };
  GraphProxConfig c;
  c.node_channels = bounded(m.node_channels(), "node_channels");
  c.layers = bounded(m.layers(), "layers");
  c.width = bounded(m.width(), "width");
  c.actor_radius = bounded(m.actor_radius(), "actor_radius");
  c.hidden = bounded(m.hidden(), "hidden");
  c.aggregation = m.aggregation();
  try {
    c.update = parse_message_update(m.update());
    c.critic = parse_critic_kind(m.critic());
    validate(c);
  } catch (const std::invalid_argument& e) {
    throw WeightsError(std::string("model: ") + e.what());
  }
  return c;
}

PolicyWeights to_weights(GraphProxNet& net, uint64_t version) {
  PolicyWeights w;
  w.set_version(version);
  *w.mutable_model() = to_proto(net->config());
  for (const auto& [name, value] : named_state(net)) {
    const torch::Tensor t = value.detach().to(torch::kFloat32).contiguous().cpu();
    NamedTensor* out = w.add_tensors();
    out->set_name(name);
    for (int64_t d : t.sizes()) out->add_shape(d);
    out->set_data(t.data_ptr(), static_cast<size_t>(t.numel()) * sizeof(float));
  }
  return w;
}

void load_weights(const PolicyWeights& w, GraphProxNet& net) {
  if (!same_config(from_proto(w.model()), net->config())) {
    throw WeightsError("model settings differ from this network's");
  }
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

}  // namespace gp
