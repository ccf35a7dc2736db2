#include "modelspec/model_proto.h"

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>

#include <cstdint>

namespace gp {
namespace {

namespace pb = ::graphprox::proto;

// Reads the fields of one sub-message, reporting errors under `prefix`.
class FieldReader {
 public:
  FieldReader(std::string prefix, MissingFields missing)
      : prefix_(std::move(prefix)), missing_(missing) {}

  [[noreturn]] void fail(const std::string& field, const std::string& reason) const {
    throw ModelSpecError(prefix_ + field, reason);
  }

  // False when the field is absent and defaults are allowed.
  bool present(bool has, const char* field) const {
    if (!has && missing_ == MissingFields::kReject) fail(field, "required");
    return has;
  }

  void number(bool has, uint64_t value, const char* field, int lo, int hi, int& out) const {
    if (!present(has, field)) return;
    if (value < static_cast<uint64_t>(lo))
      fail(field, "must be >= " + std::to_string(lo) + ", got " + std::to_string(value));
    if (value > static_cast<uint64_t>(hi))
      fail(field, "must be <= " + std::to_string(hi) + ", got " + std::to_string(value));
    out = static_cast<int>(value);
  }

  // `parse` throws std::invalid_argument for an unknown name.
  template <class T, class Parse>
  void name(bool has, const std::string& value, const char* field, Parse parse, T& out) const {
    if (!present(has, field)) return;
    try {
      out = parse(value);
    } catch (const std::invalid_argument& e) {
      fail(field, e.what());
    }
  }

  void node_channels(bool has, uint32_t value, int expected, int& out) const {
    out = expected;
    if (present(has, "node_channels") && value != static_cast<uint32_t>(expected)) {
      fail("node_channels", "must be " + std::to_string(expected) +
                                " (the featuriser's with these features), got " +
                                std::to_string(value));
    }
  }

 private:
  std::string prefix_;
  MissingFields missing_;
};

constexpr uint32_t kMaxHoldLimit = 1u << 20;

FeatureSpec read_features(const pb::FeatureConfig& m, const FieldReader& r) {
  FeatureSpec f;
  if (r.present(m.has_direction_channels(), "direction_channels"))
    f.direction_channels = m.direction_channels();
  r.number(m.has_max_distance(), m.max_distance(), "max_distance", 0, 1 << 30, f.max_distance);
  // Added after policies were published: absent means off, even in a weights
  // message.
  if (m.has_route_around_parked()) f.route_around_parked = m.route_around_parked();
  if (m.has_scale_free()) f.scale_free = m.scale_free();
  if (m.has_priority()) f.priority = m.priority();
  if (m.has_pibt_priority()) f.pibt_priority = m.pibt_priority();
  if (m.has_hold_unsafe_goals()) f.hold_unsafe_goals = m.hold_unsafe_goals();
  const auto hold_limit = [&](bool has, uint32_t value, const char* field, int& out) {
    if (!has) return;
    if (value > kMaxHoldLimit)
      r.fail(field,
             "must be <= " + std::to_string(kMaxHoldLimit) + ", got " + std::to_string(value));
    out = static_cast<int>(value);
  };
  hold_limit(m.has_hold_patience(), m.hold_patience(), "hold_patience", f.hold_patience);
  hold_limit(m.has_hold_protected_stall(), m.hold_protected_stall(), "hold_protected_stall",
             f.hold_protected_stall);
  if (m.has_hold_release_in_the_way()) f.hold_release_in_the_way = m.hold_release_in_the_way();
  if (m.has_hold_joint_arrivals()) f.hold_joint_arrivals = m.hold_joint_arrivals();
  if (m.has_hold_release_when_trapped())
    f.hold_release_when_trapped = m.hold_release_when_trapped();
  if (const auto conflict = feature_conflict(f)) r.fail(conflict->field, conflict->reason);
  return f;
}

GraphProxConfig read_graphprox(const pb::GraphProxModel& m, int channels, int robot,
                               const FieldReader& r) {
  GraphProxConfig c;
  c.robot_features = robot;
  r.node_channels(m.has_node_channels(), m.node_channels(), channels, c.node_channels);
  r.number(m.has_layers(), m.layers(), "layers", 0, 64, c.layers);
  r.number(m.has_width(), m.width(), "width", 1, 4096, c.width);
  r.number(m.has_actor_radius(), m.actor_radius(), "actor_radius", 0, 32, c.actor_radius);
  r.number(m.has_hidden(), m.hidden(), "hidden", 1, 4096, c.hidden);
  r.name(m.has_update(), m.update(), "update", parse_message_update, c.update);
  r.name(m.has_critic(), m.critic(), "critic", parse_critic_kind, c.critic);
  if (r.present(m.has_aggregation(), "aggregation")) {
    if (m.aggregation() != "mean")
      r.fail("aggregation", "must be \"mean\" (the only one), got \"" + m.aggregation() + "\"");
    c.aggregation = m.aggregation();
  }
  // Added after policies were published: absent means 0, even in a weights
  // message.
  if (m.has_intent_rounds()) {
    r.number(true, m.intent_rounds(), "intent_rounds", 0, kMaxIntentRounds, c.intent_rounds);
    if (c.intent_rounds > 0 && robot < kRobotTie + 1)
      r.fail("intent_rounds",
             "needs features.priority: the priority inputs say which robots outrank which");
  }
  if (m.has_ranked_intents()) {
    c.ranked_intents = m.ranked_intents();
    if (c.ranked_intents && c.intent_rounds == 0)
      r.fail("ranked_intents", "needs intent_rounds > 0: it changes how the last round reads");
  }
  if (m.has_reserved_intents()) {
    c.reserved_intents = m.reserved_intents();
    if (c.reserved_intents && !c.ranked_intents)
      r.fail("reserved_intents", "needs ranked_intents: only a ranked round has moves to reserve");
  }
  return c;
}

MappoCnnConfig read_mappo_cnn(const pb::MappoCnnModel& m, int channels, int robot,
                              const FieldReader& r) {
  MappoCnnConfig c;
  c.robot_features = robot;
  r.node_channels(m.has_node_channels(), m.node_channels(), channels, c.node_channels);
  r.number(m.has_window_radius(), m.window_radius(), "window_radius", 1, 32, c.window_radius);
  r.number(m.has_channels(), m.channels(), "channels", 1, 1024, c.channels);
  r.number(m.has_conv_layers(), m.conv_layers(), "conv_layers", 1, 16, c.conv_layers);
  r.number(m.has_critic_conv_layers(), m.critic_conv_layers(), "critic_conv_layers", 1, 16,
           c.critic_conv_layers);
  r.number(m.has_hidden(), m.hidden(), "hidden", 1, 4096, c.hidden);
  if (c.conv_layers > c.window_radius) {
    r.fail("conv_layers", "must be <= window_radius (" + std::to_string(c.window_radius) +
                              "): each 3x3 convolution shrinks the window by 2, got " +
                              std::to_string(c.conv_layers));
  }
  return c;
}

}  // namespace

pb::GraphProxModel to_proto(const GraphProxConfig& c) {
  pb::GraphProxModel m;
  m.set_node_channels(static_cast<uint32_t>(c.node_channels));
  m.set_layers(static_cast<uint32_t>(c.layers));
  m.set_width(static_cast<uint32_t>(c.width));
  m.set_actor_radius(static_cast<uint32_t>(c.actor_radius));
  m.set_hidden(static_cast<uint32_t>(c.hidden));
  m.set_update(to_string(c.update));
  m.set_critic(to_string(c.critic));
  m.set_aggregation(c.aggregation);
  if (c.intent_rounds > 0) m.set_intent_rounds(static_cast<uint32_t>(c.intent_rounds));
  if (c.ranked_intents) m.set_ranked_intents(true);
  if (c.reserved_intents) m.set_reserved_intents(true);
  return m;
}

pb::MappoCnnModel to_proto(const MappoCnnConfig& c) {
  pb::MappoCnnModel m;
  m.set_node_channels(static_cast<uint32_t>(c.node_channels));
  m.set_window_radius(static_cast<uint32_t>(c.window_radius));
  m.set_channels(static_cast<uint32_t>(c.channels));
  m.set_conv_layers(static_cast<uint32_t>(c.conv_layers));
  m.set_critic_conv_layers(static_cast<uint32_t>(c.critic_conv_layers));
  m.set_hidden(static_cast<uint32_t>(c.hidden));
  return m;
}

pb::FeatureConfig to_proto(const FeatureSpec& f) {
  pb::FeatureConfig m;
  m.set_direction_channels(f.direction_channels);
  m.set_max_distance(static_cast<uint32_t>(f.max_distance));
  m.set_route_around_parked(f.route_around_parked);
  // Written only when on, so that the specs (and fingerprints) of models
  // from before these options stay byte for byte what they were.
  if (f.scale_free) m.set_scale_free(true);
  if (f.priority) m.set_priority(true);
  if (f.pibt_priority) m.set_pibt_priority(true);
  if (f.hold_unsafe_goals) m.set_hold_unsafe_goals(true);
  if (f.hold_patience > 0) m.set_hold_patience(static_cast<uint32_t>(f.hold_patience));
  if (f.hold_protected_stall > 0)
    m.set_hold_protected_stall(static_cast<uint32_t>(f.hold_protected_stall));
  if (f.hold_release_in_the_way) m.set_hold_release_in_the_way(true);
  if (f.hold_joint_arrivals) m.set_hold_joint_arrivals(true);
  if (f.hold_release_when_trapped) m.set_hold_release_when_trapped(true);
  return m;
}

pb::ModelConfig to_proto(const ModelSpec& spec) {
  pb::ModelConfig m;
  if (spec.kind == ModelKind::kGraphProx) {
    *m.mutable_graphprox() = to_proto(spec.graphprox);
  } else {
    *m.mutable_mappo_cnn() = to_proto(spec.mappo_cnn);
  }
  *m.mutable_features() = to_proto(spec.features);
  return m;
}

ModelSpec model_spec_from_proto(const pb::ModelConfig& m, MissingFields missing) {
  const FieldReader top("", missing);
  ModelSpec spec;
  if (top.present(m.has_features(), "features"))
    spec.features = read_features(m.features(), FieldReader("features.", missing));
  const int channels = node_channels_for(spec.features);
  const int robot = robot_features_for(spec.features);
  switch (m.kind_case()) {
    case pb::ModelConfig::kGraphprox:
      spec.kind = ModelKind::kGraphProx;
      spec.graphprox =
          read_graphprox(m.graphprox(), channels, robot, FieldReader("graphprox.", missing));
      break;
    case pb::ModelConfig::kMappoCnn:
      spec.kind = ModelKind::kMappoCnn;
      spec.mappo_cnn =
          read_mappo_cnn(m.mappo_cnn(), channels, robot, FieldReader("mappo_cnn.", missing));
      break;
    case pb::ModelConfig::KIND_NOT_SET:
      if (missing == MissingFields::kReject)
        top.fail("kind", "name the model: graphprox or mappo_cnn");
      spec.graphprox.node_channels = channels;
      spec.graphprox.robot_features = robot;
      break;
  }
  try {
    validate(spec);
  } catch (const std::invalid_argument& e) {  // the checks above should have caught it
    top.fail(to_string(spec.kind), e.what());
  }
  return spec;
}

uint64_t model_fingerprint(const ModelSpec& spec) {
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream stream(&bytes);
    google::protobuf::io::CodedOutputStream out(&stream);
    out.SetSerializationDeterministic(true);
    to_proto(spec).SerializeToCodedStream(&out);
  }
  uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h ? h : 1;
}

}  // namespace gp
