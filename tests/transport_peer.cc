// transport_peer: the other process of tests/transport_test.cc. It joins a
// run on DDS (loopback config, the domain and run id it is given), does one
// thing, reports on stdout line by line and shuts its node down on every
// exit path, SIGTERM included. Modes:
//   send-chunks N     wait for a reader, write chunks env_id 0..N-1, wait for acks
//   receive-chunks N  take N chunks (or until SIGTERM), report order and counters
//   send-latest       write weights 1..3, a status and a stop, then linger until SIGTERM
//   send-bad          a scripted mix of bad envelopes between good ones (see below)
//   heartbeat         a heartbeat every --period seconds until SIGTERM
//   listen            read trajectory, weights, status and heartbeats for --timeout s, count them
//   inject            for --timeout s, every --period s write a chunk, weights and a stop
//                     that a learner or actor of the run would notice if it took them
// --security-dir DIR --identity NAME join with DDS Security (deploy/security/ layout).

#include <sys/prctl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <iostream>
#include <string>
#include <thread>

#include "transport/dds_node.h"
#include "transport/stop_signals.h"
#include "transport_settings/security_settings.h"

namespace gp::transport {
namespace {

struct PeerArgs {
  std::string mode;
  uint32_t count = 0;
  std::string run_id;
  TransportSettings settings;
  size_t bytes = 100;
  double period_s = 0.05;
  double timeout_s = 60.0;  // every wait is bounded
};

void say(const std::string& line) { std::cout << line << std::endl; }

std::string counter_line(const std::map<std::string, uint64_t>& counters) {
  std::string s = "counters";
  for (const auto& [k, v] : counters) s += " " + k + "=" + std::to_string(v);
  return s;
}

proto::TrajectoryChunk chunk(uint32_t env_id, size_t bytes) {
  proto::TrajectoryChunk c;
  c.set_actor_id(7);
  c.set_env_id(env_id);
  c.set_policy_version(1);
  c.set_actions(std::string(bytes, static_cast<char>('a' + env_id % 26)));
  return c;
}

// Sleeps until SIGTERM/SIGINT or the timeout.
void linger(double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!stop_requested() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

int send_chunks(DdsNode& node, const PeerArgs& a) {
  TrajectoryWriter w = node.writer<proto::TrajectoryChunk>();
  if (!w.wait_for_readers(1, a.timeout_s)) return say("error no reader"), 1;
  say("ready");
  for (uint32_t i = 0; i < a.count && !stop_requested(); ++i) w.write(chunk(i, a.bytes));
  if (!w.wait_for_acks(a.timeout_s)) return say("error acks"), 1;
  say("sent " + std::to_string(w.samples_written()));
  return 0;
}

int receive_chunks(DdsNode& node, const PeerArgs& a) {
  TrajectoryReader r = node.reader<proto::TrajectoryChunk>();
  say("ready");
  uint32_t received = 0;
  bool in_order = true;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(a.timeout_s);
  while (received < a.count && !stop_requested() && std::chrono::steady_clock::now() < deadline) {
    auto c = r.take(0.05);
    if (!c) continue;
    in_order = in_order && c->message.env_id() == received;
    ++received;
    if (received % 10 == 0) say("progress " + std::to_string(received));
  }
  say("received " + std::to_string(received) + " in_order=" + (in_order ? "1" : "0"));
  say(counter_line(r.counters()));
  if (stop_requested()) say("stopped");
  return received == a.count || stop_requested() ? 0 : 1;
}

int send_latest(DdsNode& node, const PeerArgs& a) {
  WeightsWriter weights = node.writer<proto::PolicyWeights>();
  StatusWriter status = node.writer<proto::Status>();
  ControlWriter control = node.writer<proto::Control>();
  for (uint64_t v = 1; v <= 3; ++v) {
    proto::PolicyWeights w;
    w.set_version(v);
    proto::NamedTensor* t = w.add_tensors();
    t->set_name("w");
    t->add_shape(static_cast<int64_t>(a.bytes / 4));
    t->set_data(std::string(a.bytes / 4 * 4, static_cast<char>(v)));
    weights.write(w);
  }
  proto::Status s;
  s.set_run_id(node.run_id());
  s.set_policy_version(3);
  s.set_phase(graphprox::proto::training);
  status.write(s);
  proto::Control c;
  c.set_command(proto::Control::COMMAND_STOP);
  c.set_reason("test");
  control.write(c);
  say("ready");
  linger(a.timeout_s);
  say("stopped");
  return 0;
}

// Sequence numbers and expected verdicts, in order: 1 ok, 2 ok, 3 oversize,
// 3 run_id, 3 unknown_kind, 3 wrong_kind, 3 malformed (its sequence number
// counts: the envelope was sound), 2 reordered, 3 duplicate, 7 ok with a gap
// of 3, 8 ok.
int send_bad(DdsNode& node, const PeerArgs& a) {
  EnvelopeWriter w = node.raw_writer(Topic::kTrajectory);
  if (!w.wait_for_readers(1, a.timeout_s)) return say("error no reader"), 1;
  const auto good = [&](uint64_t seq) {
    RawEnvelope e;
    e.run_id = node.run_id();
    e.sender_id = node.sender_id();
    e.sequence = seq;
    e.kind = proto::PAYLOAD_TRAJECTORY;
    chunk(static_cast<uint32_t>(seq), 16).SerializeToString(&e.payload);
    return e;
  };
  w.write_raw(good(1));
  w.write_raw(good(2));
  RawEnvelope e = good(3);
  e.payload = std::string(a.bytes, 'x');  // a.bytes is above the reader's limit
  w.write_raw(e);
  e = good(3);
  e.run_id = "another-run";
  w.write_raw(e);
  e = good(3);
  e.kind = 99;
  w.write_raw(e);
  e = good(3);
  e.kind = proto::PAYLOAD_WEIGHTS;
  w.write_raw(e);
  e = good(3);
  e.payload = std::string(8, '\xff');  // a varint tag that never ends
  w.write_raw(e);
  w.write_raw(good(2));
  w.write_raw(good(3));
  w.write_raw(good(7));
  w.write_raw(good(8));
  if (!w.wait_for_acks(a.timeout_s)) return say("error acks"), 1;
  say("sent");
  linger(a.timeout_s);
  return 0;
}

int heartbeat(DdsNode& node, const PeerArgs& a) {
  HeartbeatWriter w = node.writer<proto::Heartbeat>();
  say("ready");
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(a.timeout_s);
  uint64_t beats = 0;
  while (!stop_requested() && std::chrono::steady_clock::now() < deadline) {
    proto::Heartbeat h;
    h.set_actor_id(7);
    h.set_pid(static_cast<uint32_t>(getpid()));
    h.set_state(graphprox::proto::running);
    h.set_env_steps(++beats);
    w.write(h);
    std::this_thread::sleep_for(std::chrono::duration<double>(a.period_s));
  }
  say("stopped");
  return 0;
}

// Counts what arrives on the topics a stranger would want to read.
int listen(DdsNode& node, const PeerArgs& a) {
  TrajectoryReader chunks = node.reader<proto::TrajectoryChunk>();
  WeightsReader weights = node.reader<proto::PolicyWeights>();
  StatusReader status = node.reader<proto::Status>();
  HeartbeatReader beats = node.reader<proto::Heartbeat>();
  say("ready");
  uint64_t n_chunks = 0, n_weights = 0, n_status = 0, n_beats = 0;
  uint64_t weights_version = 0, actor_version = 0;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(a.timeout_s);
  while (!stop_requested() && std::chrono::steady_clock::now() < deadline) {
    n_chunks += chunks.take_all(1000, 0.02).size();
    for (const auto& w : weights.take_all(10, 0)) {
      ++n_weights;
      weights_version = std::max(weights_version, w.message.version());
    }
    n_status += status.take_all(100, 0).size();
    for (const auto& h : beats.take_all(1000, 0)) {
      ++n_beats;
      actor_version = std::max(actor_version, h.message.policy_version());
    }
  }
  say("listened trajectory=" + std::to_string(n_chunks) + " weights=" + std::to_string(n_weights) +
      " status=" + std::to_string(n_status) + " heartbeat=" + std::to_string(n_beats) +
      " weights_version=" + std::to_string(weights_version) +
      " actor_version=" + std::to_string(actor_version));
  return 0;
}

// Writes what would disturb a run if taken: chunks claiming an unpublished
// policy version (the learner would count them), weights of a far newer
// version (actors would load them) and a stop (actors would exit).
int inject(DdsNode& node, const PeerArgs& a) {
  TrajectoryWriter chunks = node.writer<proto::TrajectoryChunk>();
  WeightsWriter weights = node.writer<proto::PolicyWeights>();
  ControlWriter control = node.writer<proto::Control>();
  say("ready");
  uint64_t written = 0;
  uint32_t most_matched = 0;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(a.timeout_s);
  while (!stop_requested() && std::chrono::steady_clock::now() < deadline) {
    proto::TrajectoryChunk c = chunk(static_cast<uint32_t>(written), a.bytes);
    c.set_policy_version(999999);
    chunks.write(c);
    proto::PolicyWeights w;
    w.set_version(999999);
    weights.write(w);
    proto::Control stop;
    stop.set_command(proto::Control::COMMAND_STOP);
    stop.set_reason("injected");
    control.write(stop);
    ++written;
    most_matched = std::max({most_matched, chunks.matched_readers(), weights.matched_readers(),
                             control.matched_readers()});
    std::this_thread::sleep_for(std::chrono::duration<double>(a.period_s));
  }
  say("injected=" + std::to_string(written) + " matched=" + std::to_string(most_matched));
  return 0;
}

int run(const PeerArgs& a) {
  DdsNode node(a.run_id, "peer-" + std::to_string(getpid()), a.settings);
  int status = 1;
  if (a.mode == "send-chunks") status = send_chunks(node, a);
  if (a.mode == "receive-chunks") status = receive_chunks(node, a);
  if (a.mode == "send-latest") status = send_latest(node, a);
  if (a.mode == "send-bad") status = send_bad(node, a);
  if (a.mode == "heartbeat") status = heartbeat(node, a);
  if (a.mode == "listen") status = listen(node, a);
  if (a.mode == "inject") status = inject(node, a);
  node.shutdown();
  return status;
}

}  // namespace
}  // namespace gp::transport

int main(int argc, char** argv) {
  using namespace gp::transport;
  // Stop cleanly if the test that started us dies.
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  install_stop_signals();
  PeerArgs a;
  CLI::App app{"GraphProx transport test peer"};
  app.add_option("mode", a.mode)->required();
  app.add_option("--count", a.count);
  app.add_option("--run-id", a.run_id)->required();
  app.add_option("--domain", a.settings.domain_id)->required();
  app.add_option("--queue", a.settings.trajectory_queue);
  app.add_option("--max-blocking", a.settings.max_blocking_time_s);
  app.add_option("--bytes", a.bytes);
  app.add_option("--period", a.period_s);
  app.add_option("--timeout", a.timeout_s);
  std::string security_dir, identity;
  app.add_option("--security-dir", security_dir);
  app.add_option("--identity", identity);
  CLI11_PARSE(app, argc, argv);
  try {
    if (!security_dir.empty()) {
      a.settings.security = gp::transport::security_from_dir(security_dir, identity);
      const std::string missing = gp::transport::first_missing_file(a.settings.security);
      if (!missing.empty()) return say("error no such file: " + missing), 1;
    }
    return run(a);
  } catch (const std::exception& e) {
    std::cout << "error " << e.what() << std::endl;
    return 1;
  }
}
