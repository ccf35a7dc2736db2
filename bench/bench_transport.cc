// graphprox bench transport. Both cases use the trajectory topic's QoS
// (reliable, keep-all, bounded queue), so the writer can only run as fast as
// the reader takes and parses: samples written over the time until every one
// was acknowledged is the delivered rate. Prints, asserts nothing.

#include "bench/bench_transport.h"

#include <signal.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <stdexcept>
#include <vector>

#include "transport/dds_node.h"
#include "transport_settings/security_settings.h"
#include "util/child_process.h"
#include "util/input_error.h"
#include "util/json_writer.h"

namespace gp::bench {
namespace {

using Clock = std::chrono::steady_clock;
namespace tp = gp::transport;
namespace proto = ::graphprox::proto;

constexpr uint32_t kEndOfCase = 0xffffffffu;  // env_id of the chunk that closes a case
constexpr double kTimeout = 30.0;

struct BenchCase {
  const char* name;
  size_t payload_bytes;
};
// 900 kB against 1 MB shows Cyclone 0.10's cliff: from about 1 MB per
// sample (most likely past its default 1 MiB receive buffer) it is ~10x slower.
const BenchCase kCases[] = {{"chunk", 50000}, {"weights_900k", 900000}, {"weights_1m", 1000000}};

struct CaseResult {
  BenchCase spec;
  uint64_t samples = 0;
  uint64_t received = 0;
  double seconds = 0;
};

tp::SecuritySettings bench_security(const BenchTransportArgs& a) {
  if (a.security_dir.empty()) return {};
  if (a.identity.empty()) {
    throw InputError("--identity", 0,
                     "give --identity NAME (or set GRAPHPROX_SECURITY_IDENTITY) with --security");
  }
  if (!tp::valid_identity_name(a.identity)) {
    throw InputError("--identity", 0, "not an identity name: '" + a.identity + "'");
  }
  tp::SecuritySettings s = tp::security_from_dir(a.security_dir, a.identity);
  const std::string missing = tp::first_missing_file(s);
  if (!missing.empty()) {
    throw InputError("--security", 0,
                     "no such file: " + missing + " (deploy/security/make_security.sh makes it)");
  }
  return s;
}

tp::TransportSettings bench_settings(const BenchTransportArgs& a) {
  tp::TransportSettings s;
  s.domain_id = a.domain_id;
  s.max_chunk_bytes = 2 << 20;
  s.security = bench_security(a);
  return s;
}

proto::TrajectoryChunk payload(uint32_t env_id, size_t bytes) {
  proto::TrajectoryChunk c;
  c.set_env_id(env_id);
  c.set_actions(std::string(bytes, 'x'));
  return c;
}

// The reading process: counts the chunks of each case and reports the count
// when the case's end marker arrives.
int receive(const BenchTransportArgs& a) {
  prctl(PR_SET_PDEATHSIG, SIGTERM);  // never outlive the writing side
  tp::DdsNode node(a.run_id, "bench-reader", bench_settings(a));
  tp::TrajectoryReader reader = node.reader<proto::TrajectoryChunk>();
  std::cout << "ready" << std::endl;
  size_t cases_done = 0;
  uint64_t received = 0;
  auto last = Clock::now();
  while (cases_done < std::size(kCases)) {
    auto c = reader.take(1.0);
    if (!c) {
      if (std::chrono::duration<double>(Clock::now() - last).count() > kTimeout) return 1;
      continue;
    }
    last = Clock::now();
    if (c->message.env_id() == kEndOfCase) {
      std::cout << "received " << received << std::endl;
      received = 0;
      ++cases_done;
    } else {
      ++received;
    }
  }
  node.shutdown();
  return 0;
}

// The reader as a child process: a copy of this executable.
ChildProcess start_reader(const BenchTransportArgs& a) {
  std::vector<std::string> argv = {
      "/proc/self/exe", "bench",  "transport", "--receive",
      "--run-id",       a.run_id, "--domain",  std::to_string(a.domain_id)};
  if (!a.security_dir.empty()) {
    argv.insert(argv.end(), {"--security", a.security_dir, "--identity", a.identity});
  }
  return ChildProcess(argv, {{}, "", /*capture_stdout=*/true});
}

// The reader's next stdout line; throws after the timeout.
std::string read_line(ChildProcess& reader) {
  auto line = reader.read_line(std::chrono::milliseconds(static_cast<int64_t>(kTimeout * 1000)));
  if (!line) throw std::runtime_error("the reader process did not answer");
  return *line;
}

CaseResult run_case(tp::TrajectoryWriter& writer, const BenchCase& spec, double seconds,
                    ChildProcess& reader) {
  const proto::TrajectoryChunk sample = payload(0, spec.payload_bytes);
  for (int i = 0; i < 20; ++i) writer.write(sample);  // warm up: buffers, discovery of the path
  if (!writer.wait_for_acks(kTimeout)) throw std::runtime_error("warm-up not acknowledged");
  CaseResult r;
  r.spec = spec;
  const auto start = Clock::now();
  while (std::chrono::duration<double>(Clock::now() - start).count() < seconds) {
    writer.write(sample);
    ++r.samples;
  }
  if (!writer.wait_for_acks(kTimeout)) throw std::runtime_error("samples not acknowledged");
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  writer.write(payload(kEndOfCase, 0));
  const std::string line = read_line(reader);
  if (line.rfind("received ", 0) != 0) throw std::runtime_error("reader said: " + line);
  r.received = std::stoull(line.substr(9)) - 20;  // without the warm-up
  return r;
}

int write_side(const BenchTransportArgs& args) {
  BenchTransportArgs a = args;
  a.run_id = "bench-" + std::to_string(getpid());
  if (a.identity.empty()) a.identity = tp::identity_from_env();
  tp::TransportSettings settings = bench_settings(a);  // bad security files fail here
  tp::apply_environment_overrides(settings);
  a.domain_id = settings.domain_id;
  ChildProcess reader = start_reader(a);
  if (read_line(reader) != "ready") throw std::runtime_error("the reader process did not start");
  tp::DdsNode node(a.run_id, "bench-writer", settings);
  tp::TrajectoryWriter writer = node.writer<proto::TrajectoryChunk>();
  if (!writer.wait_for_readers(1, kTimeout)) throw std::runtime_error("the reader did not match");
  std::vector<CaseResult> results;
  for (const BenchCase& c : kCases) results.push_back(run_case(writer, c, a.seconds, reader));
  node.shutdown();
  reader.wait_for(std::chrono::milliseconds(30000));

  if (args.json) {
    JsonWriter w;
    w.begin_object().key("security").value(settings.security.enabled);
    w.key("cases").begin_array();
    for (const CaseResult& r : results) {
      w.begin_object().key("case").value(r.spec.name);
      w.key("payload_bytes").value(static_cast<unsigned long long>(r.spec.payload_bytes));
      w.key("samples").value(static_cast<unsigned long long>(r.samples));
      w.key("received").value(static_cast<unsigned long long>(r.received));
      w.key("seconds").value(r.seconds);
      w.key("samples_per_s").value(r.samples / r.seconds);
      w.key("mb_per_s").value(r.samples * r.spec.payload_bytes / r.seconds / 1e6);
      w.end_object();
    }
    w.end_array().end_object();
    std::cout << w.str() << "\n";
  } else {
    std::printf("DDS reliable keep-all, two processes on %s, domain %u, %.1f s per case, %s\n",
                tp::user_config_given() ? "CYCLONEDDS_URI's config" : "loopback",
                settings.domain_id, args.seconds,
                settings.security.enabled ? "DDS Security on" : "no DDS Security");
    for (const CaseResult& r : results) {
      std::printf("%-12s %8zu B: %9.0f samples/s  %8.1f MB/s  (%llu sent, %llu received)\n",
                  r.spec.name, r.spec.payload_bytes, r.samples / r.seconds,
                  r.samples * r.spec.payload_bytes / r.seconds / 1e6,
                  static_cast<unsigned long long>(r.samples),
                  static_cast<unsigned long long>(r.received));
    }
  }
  return 0;
}

}  // namespace

int run_bench_transport(const BenchTransportArgs& args) {
  return args.receive ? receive(args) : write_side(args);
}

}  // namespace gp::bench
