// graphprox bench learner (see bench_learner.h). The ingest phases run the
// publishers (bench/synthetic_actors.h) as copies of this executable, with real
// chunks from the train phase's rollout. Reliable keep-all QoS
// makes writers block when the reader falls behind, so the rate at which the
// reading side takes chunks is the rate it can sustain.

#include "bench/bench_learner.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <thread>

#include "actor/rollout_worker.h"
#include "bench/bench_config.h"
#include "bench/json_output.h"
#include "bench/status_log.h"
#include "bench/synthetic_actors.h"
#include "config/run_config.h"
#include "floors/floor_cache.h"
#include "learner/chunk_ingest.h"
#include "learner/ppo_trainer.h"
#include "learner/rollout_batch.h"
#include "model/make_model.h"
#include "model/torch_runtime.h"
#include "modelspec/model_proto.h"
#include "transport/dds_node.h"
#include "transport/drop_reason.h"
#include "util/child_process.h"
#include "util/clock.h"
#include "util/json_writer.h"
#include "util/stats.h"

namespace gp::bench {
namespace {

namespace fs = std::filesystem;
namespace tp = gp::transport;
using Clock = std::chrono::steady_clock;
using graphprox::proto::TrajectoryChunk;

// ---------------------------------------------------------------- train

struct TrainFigures {
  int chunks = 0;
  int64_t transitions = 0;  // robot transitions in the batch (acting ones)
  int epochs = 0;
  double update_s = 0;  // median over the timed updates
  PpoTiming timing;     // of the last timed update
  double rollout_env_steps_per_s = 0;
};

TrainFigures bench_train(const RunSetup& setup, int updates, std::vector<TrajectoryChunk>& chunks) {
  torch::manual_seed(setup.seed);
  const ActorCritic model = make_model(setup.model);
  RolloutWorker worker(setup, 0, setup.model.features);
  worker.set_policy(model, 0);
  const size_t want = static_cast<size_t>(setup.ppo.batch_chunks);
  worker.collect();  // warm up
  const uint64_t steps_before = worker.env_steps();
  const auto start = Clock::now();
  while (chunks.size() < want) {
    for (const TrajectoryChunk& c : worker.collect()) chunks.push_back(c);
  }
  TrainFigures f;
  f.rollout_env_steps_per_s =
      static_cast<double>(worker.env_steps() - steps_before) / seconds_since(start);
  chunks.resize(want);

  // With training floors every chunk brings its floor and robot count.
  FloorCache floors;
  RolloutBatch batch(setup.floors ? 0 : setup.robots);
  for (const TrajectoryChunk& c : chunks) {
    std::shared_ptr<const GridMap> floor;
    if (c.has_floor()) {
      std::string error;
      floor = floors.resolve(c.floor(), c.map_hash(), error);
      if (!floor) throw std::runtime_error("bench learner: a chunk's floor: " + error);
    }
    batch.add(c, floor);
  }
  PpoTrainer trainer(model, setup.map, setup.ppo, setup.seed, setup.model.features);
  trainer.set_imitation(setup.imitation);
  trainer.update(batch);  // warm up: allocations, Adam state
  std::vector<double> times;
  for (int i = 0; i < updates; ++i) {
    const auto t0 = Clock::now();
    f.transitions = trainer.update(batch).samples;
    times.push_back(seconds_since(t0));
  }
  f.timing = trainer.timing();
  f.chunks = static_cast<int>(want);
  f.epochs = setup.ppo.epochs;
  f.update_s = median(times);
  return f;
}

// One line: where the last update's time went.
void print_update_split(const TrainFigures& t) {
  const PpoTiming& p = t.timing;
  const double all = std::max(1e-9, p.total_s());
  const auto pct = [&](double s) { return 100.0 * s / all; };
  std::printf(
      "update  split: featurise %.0f%%, prepare forward %.0f%%, GAE %.0f%%, forward %.0f%%, loss "
      "%.0f%%, backward %.0f%%, optimiser %.0f%% (of %.2f s timed)\n",
      pct(p.featurise_s), pct(p.prepare_forward_s), pct(p.gae_s), pct(p.forward_s), pct(p.loss_s),
      pct(p.backward_s), pct(p.optimiser_s), p.total_s());
}

// ---------------------------------------------------------------- ingest

struct IngestFigures {
  uint64_t sent = 0, taken = 0, accepted = 0;
  double seconds = 0;  // first to last chunk taken
  std::map<std::string, uint64_t> dropped;
  double chunks_per_s() const { return seconds > 0 ? taken / seconds : 0.0; }
};

// One phase: the publishers write while this process takes, with the full
// receive path (`full`) or take-and-parse only.
IngestFigures ingest_phase(const BenchLearnerArgs& a, const RunSetup& setup,
                           const std::string& chunks_file, bool full, uint32_t domain) {
  const std::string run_id =
      std::string("bench-learner-") + std::to_string(getpid()) + (full ? "-ingest" : "-raw");
  tp::TransportSettings settings = setup.transport;
  settings.domain_id = domain;
  tp::DdsNode node(run_id, "bench-learner", settings);
  tp::TrajectoryReader reader = node.reader<TrajectoryChunk>();
  IngestQueue queue(1024);
  ChunkIngest ingest(*setup.map, model_fingerprint(setup.model), setup.robots,
                     setup.actor.chunk_steps, queue);
  // The training loop's part: pop and discard. Joined on every way out.
  struct Consumer {
    IngestQueue& queue;
    std::atomic<bool> stop{false};
    std::thread thread{[this] {
      while (!stop.load()) queue.pop(1, std::chrono::milliseconds(50));
    }};
    ~Consumer() {
      stop.store(true);
      queue.close();
      thread.join();
    }
  } consumer{queue};

  SyntheticActors publishers;
  for (int i = 0; i < a.publishers; ++i) {
    publishers.start(
        "learner", "--ingest-seconds",
        {a.config, chunks_file, run_id, domain, static_cast<uint32_t>(i + 1), a.ingest_seconds});
  }
  IngestFigures f;
  Clock::time_point first{}, last{};
  const auto start = Clock::now();
  while (!publishers.all_reported() || f.taken < f.sent) {
    if (seconds_since(start) > a.ingest_seconds + 2 * kTimeout) {
      throw std::runtime_error("ingest phase timed out: " + std::to_string(f.taken) + " of " +
                               std::to_string(f.sent) + " chunks taken");
    }
    size_t n = 0;
    if (full) {
      n = ingest.take_from(reader, 64, 0.02);
    } else {
      n = reader.take_all(64, 0.02).size();
    }
    if (n) {
      if (f.taken == 0) first = Clock::now();
      last = Clock::now();
      f.taken += n;
    }
    publishers.poll();
    f.sent = publishers.sent();
  }
  publishers.wait(std::chrono::milliseconds(10000));
  f.seconds = std::chrono::duration<double>(last - first).count();
  if (full) {
    f.dropped = ingest.dropped();
    uint64_t refused = 0;
    for (const auto& [reason, n] : f.dropped)
      if (reason != drop_reason_name(DropReason::kQueueFull)) refused += n;
    f.accepted = ingest.received() - refused;
  } else {
    f.accepted = f.taken;
  }
  node.shutdown();
  return f;
}

// ---------------------------------------------------------------- end to end

struct EndToEnd {
  int actors = 0;
  double wall_s = 0;           // learner's wall time at the last status
  uint64_t env_steps = 0;      // trained
  double env_steps_per_s = 0;  // from the first update on
  double transitions_per_s = 0;
  double success_rate = 0;
  uint64_t dropped = 0;
};

EndToEnd bench_end_to_end(const BenchLearnerArgs& a, const RunSetup& setup, int actors,
                          uint32_t domain) {
  const fs::path dir =
      fs::temp_directory_path() /
      ("graphprox-bench-learner-" + std::to_string(getpid()) + "-" + std::to_string(actors));
  fs::remove_all(dir);
  ChildProcess train(
      {own_executable_dir() + "/graphprox", "train", "--config", a.config, "--actors",
       std::to_string(actors), "--run-dir", dir.string(), "--max-wall",
       std::to_string(a.e2e_seconds)},
      ChildOptions{
          {"GRAPHPROX_DDS_DOMAIN=" + std::to_string(domain)}, (dir.string() + ".log"), false});
  const auto exit = train.wait_for(
      std::chrono::milliseconds(static_cast<int64_t>((a.e2e_seconds + 2 * kTimeout) * 1000)));
  if (!exit || !exit->exited || exit->status != 0) {
    throw std::runtime_error("graphprox train with " + std::to_string(actors) + " actors " +
                             (exit ? exit->describe() : "did not finish") + "; see " +
                             dir.string() + ".log");
  }
  const std::vector<graphprox::proto::Status> log =
      read_status_log((dir / "metrics.jsonl").string());
  const graphprox::proto::Status& s = log.back();
  graphprox::proto::Status first;
  bool have_first = false;
  for (const auto& row : log) {
    if (row.updates() > 0) {
      first = row;
      have_first = true;
      break;
    }
  }
  if (!have_first)
    throw std::runtime_error("no training status in " + (dir / "metrics.jsonl").string());
  EndToEnd e;
  e.actors = actors;
  e.wall_s = s.wall_s();
  e.env_steps = s.env_steps();
  const double span = s.wall_s() - first.wall_s();
  e.env_steps_per_s = span > 0 ? (s.env_steps() - first.env_steps()) / span : 0.0;
  e.transitions_per_s = e.env_steps_per_s * setup.robots;
  e.success_rate = s.success_rate();
  for (const auto& [reason, n] : s.dropped()) e.dropped += n;
  fs::remove_all(dir);
  fs::remove(dir.string() + ".log");
  return e;
}

// ---------------------------------------------------------------- report

void write_json(const BenchLearnerArgs& a, const TrainFigures& t, const IngestFigures& raw,
                const IngestFigures& full, const std::vector<EndToEnd>& e2e) {
  JsonWriter w;
  w.begin_object().key("config").value(a.config);
  w.key("train").begin_object();
  w.key("chunks").value(t.chunks).key("transitions").value(static_cast<long long>(t.transitions));
  w.key("epochs").value(t.epochs).key("update_s").value(t.update_s);
  w.key("transitions_per_s").value(t.transitions / t.update_s);
  w.key("epoch_transitions_per_s").value(t.transitions * t.epochs / t.update_s);
  w.key("rollout_env_steps_per_s").value(t.rollout_env_steps_per_s);
  w.key("split_s").begin_object();
  w.key("featurise")
      .value(t.timing.featurise_s)
      .key("prepare_forward")
      .value(t.timing.prepare_forward_s);
  w.key("gae").value(t.timing.gae_s).key("forward").value(t.timing.forward_s);
  w.key("loss").value(t.timing.loss_s).key("backward").value(t.timing.backward_s);
  w.key("optimiser").value(t.timing.optimiser_s);
  w.end_object();
  w.end_object();
  for (const auto* f : {&raw, &full}) {
    if (f->sent == 0 && f->taken == 0) continue;  // not run (training floors)
    w.key(f == &raw ? "raw_dds" : "ingest").begin_object();
    w.key("publishers").value(a.publishers);
    w.key("sent").value(static_cast<unsigned long long>(f->sent));
    w.key("accepted").value(static_cast<unsigned long long>(f->accepted));
    w.key("chunks_per_s").value(f->chunks_per_s());
    w.end_object();
  }
  w.key("end_to_end").begin_array();
  for (const EndToEnd& e : e2e) {
    w.begin_object().key("actors").value(e.actors).key("wall_s").value(e.wall_s);
    w.key("env_steps").value(static_cast<unsigned long long>(e.env_steps));
    w.key("env_steps_per_s").value(e.env_steps_per_s);
    w.key("transitions_per_s").value(e.transitions_per_s);
    w.key("success_rate").value(e.success_rate);
    w.key("dropped").value(static_cast<unsigned long long>(e.dropped));
    w.end_object();
  }
  w.end_array().end_object();
  write_json_output(a.json_path, w.str());
}

int bench(BenchLearnerArgs a) {
  configure_torch_runtime(1);
  const BenchSetup bench_setup = load_bench_setup(a.config);
  const RunSetup& setup = bench_setup.run;
  const uint32_t domain = bench_setup.transport.domain_id;

  std::vector<TrajectoryChunk> chunks;
  const TrainFigures t = bench_train(setup, a.updates, chunks);
  std::printf("graphprox bench learner: %s (%s, %d robots), one thread per process\n",
              a.config.c_str(), setup.map->name().c_str(), setup.robots);
  if (setup.floors) {
    // Chunks end with their episodes, on floors and robot counts of their own.
    std::printf(
        "train   %d chunks (one episode each, training floors), %lld robot-transitions, %d "
        "epochs: %.2f s per update = %.0f robot-transitions/s (%.0f per epoch pass)\n",
        t.chunks, static_cast<long long>(t.transitions), t.epochs, t.update_s,
        t.transitions / t.update_s, t.transitions * t.epochs / t.update_s);
    print_update_split(t);
    std::printf("rollout one actor, %d envs: %.0f env-steps/s\n", setup.actor.envs,
                t.rollout_env_steps_per_s);
    std::printf("(the ingest and end-to-end phases measure single-floor configs: skipped)\n");
    if (!a.json_path.empty()) write_json(a, t, {}, {}, {});
    return 0;
  }
  std::printf(
      "train   %d chunks x %d steps, %lld robot-transitions, %d epochs: %.2f s per update = "
      "%.0f robot-transitions/s (%.0f per epoch pass)\n",
      t.chunks, setup.actor.chunk_steps, static_cast<long long>(t.transitions), t.epochs,
      t.update_s, t.transitions / t.update_s, t.transitions * t.epochs / t.update_s);
  print_update_split(t);
  std::printf("rollout one actor, %d envs: %.0f env-steps/s = %.0f robot-transitions/s\n",
              setup.actor.envs, t.rollout_env_steps_per_s,
              t.rollout_env_steps_per_s * setup.robots);
  std::fflush(stdout);

  const std::string file =
      (fs::temp_directory_path() / ("graphprox-bench-chunks-" + std::to_string(getpid()))).string();
  write_chunks(file, chunks);
  const size_t chunk_bytes = chunks.front().ByteSizeLong();
  IngestFigures raw, full;
  try {
    raw = ingest_phase(a, setup, file, false, domain);
    full = ingest_phase(a, setup, file, true, domain);
  } catch (...) {
    fs::remove(file);
    throw;
  }
  fs::remove(file);
  for (const auto* f : {&raw, &full}) {
    std::printf(
        "%s %d publishers, %zu B chunks: %.0f chunks/s = %.0f robot-transitions/s (%llu sent, "
        "%llu accepted)\n",
        f == &raw ? "raw DDS" : "ingest ", a.publishers, chunk_bytes, f->chunks_per_s(),
        f->chunks_per_s() * setup.actor.chunk_steps * setup.robots,
        static_cast<unsigned long long>(f->sent), static_cast<unsigned long long>(f->accepted));
  }
  std::fflush(stdout);

  std::vector<EndToEnd> e2e;
  if (a.e2e_seconds > 0) {
    for (int n : a.actors) {
      e2e.push_back(bench_end_to_end(a, setup, n, domain));
      const EndToEnd& e = e2e.back();
      std::printf(
          "train   %d actor%s, %.0f s: %llu env steps, %.0f env-steps/s = %.0f "
          "robot-transitions/s trained, success %.1f%%, %llu dropped\n",
          e.actors, e.actors == 1 ? " " : "s", e.wall_s,
          static_cast<unsigned long long>(e.env_steps), e.env_steps_per_s, e.transitions_per_s,
          e.success_rate, static_cast<unsigned long long>(e.dropped));
      std::fflush(stdout);
    }
  }
  if (!a.json_path.empty()) write_json(a, t, raw, full, e2e);
  return 0;
}

}  // namespace

int run_bench_learner(const BenchLearnerArgs& args) {
  if (!args.publish) return bench(args);
  PublisherArgs p = args.publisher;
  p.config = args.config;
  p.seconds = args.ingest_seconds;
  return publish_chunks(p);
}

}  // namespace gp::bench
