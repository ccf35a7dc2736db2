// graphprox bench flood / soak (see bench_service.h).

#include "bench/bench_service.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <stdexcept>
#include <thread>

#include "actor/rollout_worker.h"
#include "bench/bench_config.h"
#include "bench/json_output.h"
#include "bench/status_log.h"
#include "bench/synthetic_actors.h"
#include "config/run_config.h"
#include "model/make_model.h"
#include "model/torch_runtime.h"
#include "transport/dds_node.h"
#include "transport/drop_reason.h"
#include "util/child_process.h"
#include "util/clock.h"
#include "util/json_writer.h"
#include "util/process_memory.h"

namespace gp::bench {
namespace {

namespace fs = std::filesystem;
namespace tp = gp::transport;
using Clock = std::chrono::steady_clock;
using graphprox::proto::Status;
using graphprox::proto::TrajectoryChunk;
using std::chrono::milliseconds;

constexpr double kMiB = 1024.0 * 1024.0;

// A fresh folder under the temp dir for one benchmark's run dir and logs.
fs::path scratch_dir(const std::string& what) {
  const fs::path dir =
      fs::temp_directory_path() / ("graphprox-bench-" + what + "-" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string domain_env(uint32_t domain) { return "GRAPHPROX_DDS_DOMAIN=" + std::to_string(domain); }

// The last status line of a learner's metrics log.
Status final_status(const fs::path& run_dir) {
  return read_status_log((run_dir / "metrics.jsonl").string()).back();
}

uint64_t transport_refusals(const Status& s) {
  uint64_t n = 0;
  for (const auto& [reason, count] : s.dropped())
    if (is_transport_drop(reason) && reason != transport_drop_name(tp::ReceiveEvent::kGap))
      n += count;
  return n;
}

uint64_t ingest_drops(const Status& s) {
  uint64_t n = 0;
  for (const auto& [reason, count] : s.dropped())
    if (!is_transport_drop(reason)) n += count;
  return n;
}

ChildProcess start_learner(const std::string& config, const fs::path& dir, uint32_t domain,
                           std::vector<std::string> extra) {
  std::vector<std::string> argv = {own_executable_dir() + "/graphprox-learner", "--config", config,
                                   "--run-dir", (dir / "run").string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return ChildProcess(argv, {{domain_env(domain)}, (dir / "learner.log").string()});
}

// Waits for the learner's first status; throws naming its log otherwise.
Status first_status(tp::StatusReader& status, ChildProcess& learner, const fs::path& dir) {
  const auto start = Clock::now();
  while (seconds_since(start) < kTimeout && learner.running())
    if (auto s = status.take(0.2)) return s->message;
  throw std::runtime_error("the learner published no status; see " +
                           (dir / "learner.log").string());
}

// ---------------------------------------------------------------- flood

struct FloodFigures {
  uint64_t sent = 0;
  double publish_s = 0;
  Status last;
  uint64_t peak_rss = 0;
  std::vector<std::pair<double, uint64_t>> rss;  // (seconds, bytes)
  ChildExit learner_exit;
};

int flood(BenchFloodArgs a) {
  configure_torch_runtime(1);
  const BenchSetup bench_setup = load_bench_setup(a.config);
  const RunSetup& setup = bench_setup.run;
  const tp::TransportSettings& settings = bench_setup.transport;
  const fs::path dir = scratch_dir("flood");

  torch::manual_seed(setup.seed);
  RolloutWorker worker(setup, 0, setup.model.features);
  worker.set_policy(make_model(setup.model), 0);
  const std::vector<TrajectoryChunk> chunks = worker.collect();
  const std::string chunks_file = (dir / "chunks.bin").string();
  write_chunks(chunks_file, chunks);

  ChildProcess learner =
      start_learner(a.config, dir, settings.domain_id, {"--status-period", "0.5"});
  tp::DdsNode node(setup.run_id, "bench-flood", settings);
  tp::StatusReader status = node.reader<Status>();
  FloodFigures f;
  f.last = first_status(status, learner, dir);

  SyntheticActors publishers;
  for (int i = 0; i < a.publishers; ++i) {
    publishers.start("flood", "--seconds",
                     {a.config, chunks_file, setup.run_id, settings.domain_id,
                      static_cast<uint32_t>(1000 + i), a.seconds},
                     (dir / ("publisher-" + std::to_string(i) + ".log")).string());
  }
  const auto start = Clock::now();
  Clock::time_point last_sample = start - std::chrono::hours(1);
  const auto sample = [&] {
    if (seconds_since(last_sample) < 0.5) return;
    last_sample = Clock::now();
    const ProcessMemory m = process_memory(learner.pid());
    f.rss.emplace_back(seconds_since(start), m.rss_bytes);
    f.peak_rss = std::max(f.peak_rss, m.peak_bytes);
  };
  while (!publishers.all_reported()) {
    if (seconds_since(start) > a.seconds + 2 * kTimeout)
      throw std::runtime_error("publishers timed out");
    if (!learner.running())
      throw std::runtime_error("the learner ended; see " + (dir / "learner.log").string());
    for (auto s = status.take(0.05); s; s = status.take(0.0)) f.last = s->message;
    sample();
    publishers.poll();
  }
  f.sent = publishers.sent();
  f.publish_s = seconds_since(start);
  // Every sample was acknowledged and its writer is still there; wait until
  // the learner has taken them all.
  const auto settle = Clock::now();
  while (f.last.chunks_received() + transport_refusals(f.last) < f.sent &&
         seconds_since(settle) < kTimeout) {
    for (auto s = status.take(0.1); s; s = status.take(0.0)) f.last = s->message;
    sample();
  }
  last_sample = start - std::chrono::hours(1);
  sample();
  publishers.stop(milliseconds(static_cast<int64_t>(kTimeout * 1000)));
  learner.signal(SIGTERM);
  const auto e = learner.wait_for(milliseconds(static_cast<int64_t>(kTimeout * 1000)));
  f.learner_exit = e ? *e : learner.stop(milliseconds(2000));
  node.shutdown();
  f.last = final_status(dir / "run");

  const Status& s = f.last;
  const uint64_t delivered = s.chunks_received() + transport_refusals(s);
  const uint64_t accounted = s.chunks_trained() + ingest_drops(s);
  const bool sent_ok = delivered == f.sent, received_ok = accounted == s.chunks_received();
  uint64_t max_rss = 0;
  for (const auto& [t, b] : f.rss) max_rss = std::max(max_rss, b);
  std::printf(
      "graphprox bench flood: %s (%d robots, %zu B chunks), %d synthetic actors for %.0f s\n",
      a.config.c_str(), setup.robots, chunks.front().ByteSizeLong(), a.publishers, a.seconds);
  std::printf("sent      %llu chunks (%.0f chunks/s offered)\n",
              static_cast<unsigned long long>(f.sent), f.sent / f.publish_s);
  std::printf("learner   received %llu, refused by the transport %llu: %s\n",
              static_cast<unsigned long long>(s.chunks_received()),
              static_cast<unsigned long long>(transport_refusals(s)),
              sent_ok ? "every chunk sent is accounted for" : "MISSING CHUNKS");
  std::printf(
      "          trained %llu, dropped %llu:", static_cast<unsigned long long>(s.chunks_trained()),
      static_cast<unsigned long long>(ingest_drops(s)));
  for (const auto& [reason, n] :
       std::map<std::string, uint64_t>(s.dropped().begin(), s.dropped().end()))
    std::printf(" %s=%llu", reason.c_str(), static_cast<unsigned long long>(n));
  std::printf(" (%s)\n", received_ok ? "received = trained + dropped" : "ACCOUNTING MISMATCH");
  std::printf("          %llu updates, %s\n", static_cast<unsigned long long>(s.updates()),
              f.learner_exit.describe().c_str());
  std::printf(
      "memory    learner peak RSS %.0f MiB (VmHWM); RSS sampled every 0.5 s: max %.0f MiB\n",
      f.peak_rss / kMiB, max_rss / kMiB);

  if (!a.json_path.empty()) {
    JsonWriter w;
    w.begin_object().key("config").value(a.config).key("publishers").value(a.publishers);
    w.key("seconds")
        .value(a.seconds)
        .key("chunk_bytes")
        .value(static_cast<unsigned long long>(chunks.front().ByteSizeLong()));
    w.key("sent").value(static_cast<unsigned long long>(f.sent));
    w.key("received").value(static_cast<unsigned long long>(s.chunks_received()));
    w.key("transport_refused").value(static_cast<unsigned long long>(transport_refusals(s)));
    w.key("trained").value(static_cast<unsigned long long>(s.chunks_trained()));
    w.key("updates").value(static_cast<unsigned long long>(s.updates()));
    w.key("dropped").begin_object();
    for (const auto& [reason, n] :
         std::map<std::string, uint64_t>(s.dropped().begin(), s.dropped().end()))
      w.key(reason).value(static_cast<unsigned long long>(n));
    w.end_object();
    w.key("sent_accounted").value(sent_ok).key("received_accounted").value(received_ok);
    w.key("learner_exit_status").value(f.learner_exit.exited ? f.learner_exit.status : -1);
    w.key("learner_peak_rss_bytes").value(static_cast<unsigned long long>(f.peak_rss));
    w.key("rss").begin_array();
    for (const auto& [t, b] : f.rss)
      w.begin_array().value(t).value(static_cast<unsigned long long>(b)).end_array();
    w.end_array().end_object();
    write_json_output(a.json_path, w.str());
  }
  fs::remove_all(dir);
  return 0;
}

// ---------------------------------------------------------------- soak

struct Series {
  std::string name;
  pid_t pid = 0;
  std::vector<double> mib;  // one per sample
};

// Least-squares slope of y over x, per unit of x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = x.size();
  if (n < 2) return 0.0;
  double mx = 0, my = 0;
  for (size_t i = 0; i < n; ++i) mx += x[i] / n, my += y[i] / n;
  double sxy = 0, sxx = 0;
  for (size_t i = 0; i < n; ++i) sxy += (x[i] - mx) * (y[i] - my), sxx += (x[i] - mx) * (x[i] - mx);
  return sxx > 0 ? sxy / sxx : 0.0;
}

int soak(BenchSoakArgs a) {
  const BenchSetup bench_setup = load_bench_setup(a.config);
  const RunSetup& setup = bench_setup.run;
  const tp::TransportSettings& settings = bench_setup.transport;
  const fs::path dir = scratch_dir("soak");
  ChildProcess learner =
      start_learner(a.config, dir, settings.domain_id, {"--max-wall", std::to_string(a.seconds)});
  std::vector<ChildProcess> actors;
  for (int i = 0; i < a.actors; ++i) {
    actors.emplace_back(
        std::vector<std::string>{own_executable_dir() + "/graphprox-actor", "--config", a.config,
                                 "--actor-id", std::to_string(i)},
        ChildOptions{{domain_env(settings.domain_id)},
                     (dir / ("actor-" + std::to_string(i) + ".log")).string()});
  }
  std::vector<Series> series;
  series.push_back({"learner", learner.pid(), {}});
  for (int i = 0; i < a.actors; ++i)
    series.push_back({"actor-" + std::to_string(i), actors[static_cast<size_t>(i)].pid(), {}});
  tp::DdsNode node(setup.run_id, "bench-soak", settings);
  tp::StatusReader status = node.reader<Status>();
  Status last;
  std::vector<double> times;
  std::vector<uint64_t> steps;
  std::printf("graphprox bench soak: %s, learner + %d actors for %.0f s, RSS every %.0f s\n",
              a.config.c_str(), a.actors, a.seconds, a.sample_period_s);
  std::printf("%8s %12s", "t [s]", "env steps");
  for (const Series& s : series) std::printf(" %10s", (s.name + " MiB").c_str());
  std::printf("\n");
  const auto start = Clock::now();
  double next = 0.0;
  while (learner.running()) {
    if (seconds_since(start) > a.seconds + 3 * kTimeout)
      throw std::runtime_error("the soak run overran");
    for (auto s = status.take(0.2); s; s = status.take(0.0)) last = s->message;
    if (seconds_since(start) < next) continue;
    next += a.sample_period_s;
    times.push_back(seconds_since(start));
    steps.push_back(last.env_steps());
    std::printf("%8.0f %12llu", times.back(), static_cast<unsigned long long>(last.env_steps()));
    for (Series& s : series) {
      s.mib.push_back(process_memory(s.pid).rss_bytes / kMiB);
      std::printf(" %10.1f", s.mib.back());
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  const ChildExit learner_exit = *learner.exit();
  for (ChildProcess& p : actors) p.wait_for(milliseconds(20000));
  node.shutdown();
  // Growth over the second half of the run: warm-up (allocator pools, Adam
  // state, DDS buffers) is over by then.
  const size_t half = times.size() / 2;
  const std::vector<double> late_t(times.begin() + static_cast<long>(half), times.end());
  std::printf("growth over the second half (%zu samples), MiB per minute:", late_t.size());
  JsonWriter w;
  w.begin_object().key("config").value(a.config).key("actors").value(a.actors);
  w.key("seconds").value(a.seconds).key("sample_period_s").value(a.sample_period_s);
  w.key("env_steps").value(static_cast<unsigned long long>(last.env_steps()));
  w.key("learner_exit_status").value(learner_exit.exited ? learner_exit.status : -1);
  w.key("times").begin_array();
  for (double t : times) w.value(t);
  w.end_array().key("processes").begin_array();
  for (const Series& s : series) {
    const std::vector<double> late(s.mib.begin() + static_cast<long>(half), s.mib.end());
    const double per_min = slope(late_t, late) * 60.0;
    const double first = late.empty() ? 0.0 : late.front(),
                 peak = *std::max_element(s.mib.begin(), s.mib.end());
    std::printf(" %s %+.2f (%.0f -> %.0f MiB, peak %.0f)", s.name.c_str(), per_min, first,
                late.empty() ? 0.0 : late.back(), peak);
    w.begin_object().key("name").value(s.name).key("growth_mib_per_min").value(per_min);
    w.key("peak_mib").value(peak).key("rss_mib").begin_array();
    for (double m : s.mib) w.value(m);
    w.end_array().end_object();
  }
  w.end_array().end_object();
  std::printf("\nlearner: %s; %llu env steps\n", learner_exit.describe().c_str(),
              static_cast<unsigned long long>(last.env_steps()));
  if (!a.json_path.empty()) {
    write_json_output(a.json_path, w.str());
  }
  fs::remove_all(dir);
  return learner_exit.exited && learner_exit.status == 0 ? 0 : 1;
}

}  // namespace

int run_bench_flood(const BenchFloodArgs& args) {
  if (!args.publish) return flood(args);
  PublisherArgs p = args.publisher;
  p.config = args.config;
  p.seconds = args.seconds;
  p.follow_version = true;
  return publish_chunks(p);
}

int run_bench_soak(const BenchSoakArgs& args) { return soak(args); }

}  // namespace gp::bench
