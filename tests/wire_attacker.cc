// wire_attacker: the hostile process of tests/wire_input_test.cc. It joins a
// training run on DDS (loopback, the domain it is given) and sends one of
// each kind of bad input, so the test can check that each is refused and
// counted by reason and that nothing reaches the model. Modes:
//   chunks   to the learner, once its policy version is past the lag limit:
//            malformed Protobuf, another run id, an oversize payload, an unknown
//            and a wrong payload kind, another map, another model, NaN and
//            infinite numbers, a node off the map, an action out of range,
//            arrays of the wrong length, another robot count, too many steps,
//            a stale and a future policy version, a duplicated and a
//            reordered sequence number
//   weights  to the actors: malformed Protobuf, another run id, an oversize
//            payload, and weights with version 1000000 that describe no valid
//            model, each until the actors' heartbeats count it
// It prints "sent" and then lingers until SIGTERM (a writer that vanishes at
// once could take undelivered samples with it).

#include <sys/prctl.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <thread>

#include "config/run_config.h"
#include "modelspec/model_proto.h"
#include "transport/dds_node.h"
#include "transport/stop_signals.h"

namespace gp {
namespace {

namespace proto = graphprox::proto;
using transport::RawEnvelope;

void say(const std::string& line) { std::cout << line << std::endl; }

// A chunk the validator accepts: every robot waits on node i, goal node i + N.
proto::TrajectoryChunk sound_chunk(const RunSetup& setup, uint64_t version) {
  proto::TrajectoryChunk c;
  const int n = setup.robots, t = setup.actor.chunk_steps;
  c.set_actor_id(99);
  c.set_policy_version(version);
  c.set_map_hash(setup.map->fingerprint());
  c.set_model_hash(model_fingerprint(setup.model));
  c.set_num_robots(static_cast<uint32_t>(n));
  c.set_steps(static_cast<uint32_t>(t));
  for (int k = 0; k <= t; ++k) {
    for (int i = 0; i < n; ++i) {
      c.add_positions(i);
      c.add_goals(i + n);
      c.mutable_done()->push_back('\0');
    }
  }
  for (int k = 0; k < t * n; ++k) {
    c.mutable_actions()->push_back('\0');
    c.add_log_probs(-1.6f);
    c.add_values(0.0f);
    c.add_rewards(0.0f);
  }
  return c;
}

class Attacker {
 public:
  Attacker(transport::DdsNode& node, transport::Topic topic, int kind)
      : node_(node), writer_(node.raw_writer(topic)), kind_(kind) {}

  bool wait_for_readers(double timeout_s) { return writer_.wait_for_readers(1, timeout_s); }

  // An envelope as a sound sender would make it, taking the next sequence
  // number; peek() makes one with that number without taking it (for an
  // envelope refused before its number counts, so no gap follows).
  RawEnvelope envelope(const google::protobuf::MessageLite& m) {
    RawEnvelope e = peek(m);
    ++sequence_;
    return e;
  }
  RawEnvelope peek(const google::protobuf::MessageLite& m) const {
    RawEnvelope e;
    e.run_id = node_.run_id();
    e.sender_id = node_.sender_id();
    e.sequence = sequence_ + 1;
    e.kind = kind_;
    m.SerializeToString(&e.payload);
    return e;
  }
  void send(const RawEnvelope& e) { writer_.write_raw(e); }
  void send(const google::protobuf::MessageLite& m) { send(envelope(m)); }
  bool wait_for_acks(double timeout_s) { return writer_.wait_for_acks(timeout_s); }

 private:
  transport::DdsNode& node_;
  transport::EnvelopeWriter writer_;
  int kind_;
  uint64_t sequence_ = 0;
};

int attack_learner(transport::DdsNode& node, const RunSetup& setup, double timeout_s) {
  // Stale needs a version more than max_policy_lag behind the learner's.
  transport::StatusReader status = node.reader<proto::Status>();
  const uint64_t needed = static_cast<uint64_t>(setup.ppo.max_policy_lag) + 2;
  uint64_t version = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (version < needed && std::chrono::steady_clock::now() < deadline) {
    if (auto s = status.take(0.1)) version = s->message.policy_version();
  }
  if (version < needed)
    return say("error the learner did not get past version " + std::to_string(needed)), 1;
  Attacker a(node, transport::Topic::kTrajectory, proto::PAYLOAD_TRAJECTORY);
  if (!a.wait_for_readers(timeout_s)) return say("error no learner"), 1;
  const proto::TrajectoryChunk sound = sound_chunk(setup, version);

  RawEnvelope e = a.envelope(sound);
  e.payload = std::string(16, '\xff');  // a varint that never ends
  a.send(e);
  e = a.peek(sound);
  e.run_id = "another-run";
  a.send(e);
  e = a.peek(sound);
  e.payload.assign(setup.transport.max_chunk_bytes + 1, '\0');
  a.send(e);
  e = a.peek(sound);
  e.kind = 77;
  a.send(e);
  e = a.peek(sound);
  e.kind = proto::PAYLOAD_WEIGHTS;
  a.send(e);

  const auto bad = [&](auto change) {
    proto::TrajectoryChunk c = sound;
    change(c);
    a.send(c);
  };
  bad([](proto::TrajectoryChunk& c) { c.set_map_hash(c.map_hash() + 1); });
  bad([](proto::TrajectoryChunk& c) { c.set_model_hash(c.model_hash() + 1); });
  bad([](proto::TrajectoryChunk& c) { c.set_rewards(3, std::nanf("")); });
  bad([](proto::TrajectoryChunk& c) { c.set_values(0, std::numeric_limits<float>::infinity()); });
  bad([&](proto::TrajectoryChunk& c) { c.set_positions(1, setup.map->num_nodes()); });
  bad([](proto::TrajectoryChunk& c) { (*c.mutable_actions())[2] = 7; });
  bad([](proto::TrajectoryChunk& c) { c.mutable_rewards()->RemoveLast(); });
  bad([](proto::TrajectoryChunk& c) { c.set_num_robots(c.num_robots() + 1); });
  bad([](proto::TrajectoryChunk& c) { c.set_steps(c.steps() + 1); });
  bad([&](proto::TrajectoryChunk& c) { c.set_policy_version(version - needed); });
  bad([&](proto::TrajectoryChunk& c) { c.set_policy_version(version + 1000); });
  // Sequence numbers: the last one again, then one from before it.
  RawEnvelope last = a.envelope(sound_chunk(setup, version + 2000));
  a.send(last);  // future as well: never trained on
  a.send(last);
  last.sequence -= 3;
  a.send(last);
  if (!a.wait_for_acks(timeout_s)) return say("error acks"), 1;
  say("sent");
  return 0;
}

// The weights topic keeps one sample per reader (keep-last 1), so a newer
// one from the learner can replace a bad one before the actor takes it:
// each kind is sent again until the actors' heartbeats count it.
int attack_actors(transport::DdsNode& node, const RunSetup& setup, double timeout_s) {
  Attacker a(node, transport::Topic::kWeights, proto::PAYLOAD_WEIGHTS);
  transport::HeartbeatReader beats = node.reader<proto::Heartbeat>();
  if (!a.wait_for_readers(timeout_s)) return say("error no actor"), 1;
  std::map<std::string, uint64_t> counted;  // the highest count any heartbeat showed
  const auto poll = [&](double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < until) {
      for (auto& h : beats.take_all(256, 0.05))
        for (const auto& [reason, n] : h.message.dropped())
          counted[reason] = std::max(counted[reason], n);
    }
  };
  const auto deliver = [&](const std::string& reason, const std::function<RawEnvelope()>& make) {
    poll(0.0);
    const uint64_t before = counted[reason];
    for (int attempt = 0; attempt < 40; ++attempt) {
      a.send(make());
      poll(1.5);
      if (counted[reason] > before) return true;
    }
    say("error the actors never counted " + reason);
    return false;
  };

  proto::PolicyWeights w;
  w.set_version(1000000);
  w.mutable_model()->set_width(-3);
  proto::NamedTensor* t = w.add_tensors();
  t->set_name("not.a.parameter");
  t->add_shape(2);
  t->set_data("12345678");
  const bool all = deliver("transport_malformed",
                           [&] {
                             RawEnvelope e = a.envelope(w);
                             e.payload = std::string(16, '\xff');
                             return e;
                           }) &&
                   deliver("transport_run_id",
                           [&] {
                             RawEnvelope e = a.peek(w);
                             e.run_id = "another-run";
                             return e;
                           }) &&
                   deliver("transport_oversize",
                           [&] {
                             RawEnvelope e = a.peek(w);
                             e.payload.assign(setup.transport.max_weights_bytes + 1, '\0');
                             return e;
                           }) &&
                   deliver("weights_invalid", [&] { return a.envelope(w); });
  if (!all) return 1;
  say("sent");
  return 0;
}

}  // namespace
}  // namespace gp

int main(int argc, char** argv) {
  prctl(PR_SET_PDEATHSIG, SIGTERM);  // stop if the test that started us dies
  gp::transport::install_stop_signals();
  std::string mode, config;
  uint32_t domain = 0;
  double timeout_s = 60.0;
  CLI::App app{"GraphProx wire attacker (tests)"};
  app.add_option("mode", mode)->required()->check(CLI::IsMember({"chunks", "weights"}));
  app.add_option("--config", config)->required();
  app.add_option("--domain", domain)->required();
  app.add_option("--timeout", timeout_s);
  CLI11_PARSE(app, argc, argv);
  try {
    gp::RunSetup setup = gp::load_run_config(config);
    setup.transport.domain_id = domain;
    gp::transport::DdsNode node(setup.run_id, "attacker", setup.transport);
    const int status = mode == "chunks" ? gp::attack_learner(node, setup, timeout_s)
                                        : gp::attack_actors(node, setup, timeout_s);
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (status == 0 && !gp::transport::stop_requested() &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    node.shutdown();
    return status;
  } catch (const std::exception& e) {
    std::cout << "error " << e.what() << std::endl;
    return 1;
  }
}
