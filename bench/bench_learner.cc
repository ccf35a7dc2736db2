// graphprox bench learner (see bench_learner.h). The ingest phases run the
// publishers (bench/synthetic_actors.h) as copies of this executable, with real
// chunks from the train phase's rollout. Reliable keep-all QoS
// makes writers block when the reader falls behind, so the rate at which the
// reading side takes chunks is the rate it can sustain.

#include "bench/bench_learner.h"

#include <google/protobuf/text_format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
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
#include "learner/learner_ranks.h"
#include "learner/ppo_trainer.h"
#include "learner/rollout_batch.h"
#include "model/make_model.h"
#include "model/torch_runtime.h"
#include "modelspec/model_proto.h"
#include "transport/dds_node.h"
#include "transport/drop_reason.h"
#include "util/atomic_file.h"
#include "util/child_process.h"
#include "util/clock.h"
#include "util/free_port.h"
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

// With training floors every chunk brings its floor and robot count.
RolloutBatch batch_of(const RunSetup& setup, const std::vector<TrajectoryChunk>& chunks,
                      FloorCache& floors) {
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
  return batch;
}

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

  FloorCache floors;
  const RolloutBatch batch = batch_of(setup, chunks, floors);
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

// ---------------------------------------------------------------- ranks

struct RankFigures {
  int world = 0;
  double update_s = 0;              // median wall time of an update (rank 0)
  double collective_s = 0;          // median time inside the collectives per update (rank 0)
  double gradient_allreduce_s = 0;  // one gradient all-reduce alone, back to back
  int gradient_calls = 0;           // gradient all-reduces per update
  int small_calls = 0;              // all-reduces of a few numbers per update
  int64_t parameters = 0;
  double compute_s() const { return update_s - collective_s; }
};

// Rank `rank`'s share of the batch: chunk k goes to rank k mod world.
std::vector<TrajectoryChunk> share_of(const std::vector<TrajectoryChunk>& chunks, int rank,
                                      int world) {
  std::vector<TrajectoryChunk> share;
  for (size_t k = static_cast<size_t>(rank); k < chunks.size(); k += static_cast<size_t>(world))
    share.push_back(chunks[k]);
  return share;
}

// The ranks phase: `a.learners` processes (this executable, run_rank_child)
// joined by Gloo on 127.0.0.1, each updating on its share of the batch
// saved in `chunks_file`; rank 0 prints its median update and collective
// times.
RankFigures bench_ranks(const BenchLearnerArgs& a, const RunSetup& setup,
                        const std::vector<TrajectoryChunk>& chunks,
                        const std::string& chunks_file) {
  RankFigures f;
  f.world = a.learners;
  const std::string rendezvous = "127.0.0.1:" + std::to_string(free_loopback_port());
  std::vector<ChildProcess> ranks;
  std::vector<std::string> logs;
  for (int r = 0; r < f.world; ++r) {
    logs.push_back(chunks_file + ".rank-" + std::to_string(r) + ".log");
    ranks.emplace_back(
        std::vector<std::string>{"/proc/self/exe", "bench", "learner", "--config", a.config,
                                 "--updates", std::to_string(a.updates), "--learners",
                                 std::to_string(f.world), "--rank-child", std::to_string(r),
                                 "--rendezvous", rendezvous, "--chunks", chunks_file},
        ChildOptions{{}, logs.back(), /*capture_stdout=*/r == 0});
  }
  std::optional<std::string> line = ranks[0].wait_for_line(
      "rank-figures ", std::chrono::milliseconds(static_cast<int64_t>(a.updates + 2) * 120000));
  for (int r = 0; r < f.world; ++r) {
    const auto e = ranks[r].wait_for(std::chrono::milliseconds(60000));
    if (!e || !e->exited || e->status != 0)
      throw std::runtime_error("bench learner: learner rank " + std::to_string(r) + " " +
                               (e ? e->describe() : "did not finish") + "; see " + logs[r]);
  }
  if (!line) throw std::runtime_error("bench learner: rank 0 printed no figures; see " + logs[0]);
  std::istringstream in(line->substr(13));
  in >> f.update_s >> f.collective_s >> f.gradient_allreduce_s;
  for (const std::string& log : logs) fs::remove(log);
  torch::manual_seed(setup.seed);
  for (const auto& p : make_model(setup.model)->parameters()) f.parameters += p.numel();
  int most = 0;
  for (int r = 0; r < f.world; ++r) {
    int transitions = 0;
    for (const TrajectoryChunk& c : share_of(chunks, r, f.world))
      transitions += static_cast<int>(c.steps());
    most = std::max(most, transitions);
  }
  const int minibatches = std::min(setup.ppo.minibatches, most);
  // PpoTrainer's collectives: per minibatch the gradients and two of the
  // advantages' moments; per update the transition count, the value
  // normaliser's sums, the largest share, the losses.
  f.gradient_calls = setup.ppo.epochs * minibatches;
  f.small_calls = 2 * f.gradient_calls + 3 + (setup.ppo.value_norm ? 1 : 0);
  return f;
}

// A ring all-reduce of `bytes` over W ranks: 2 (W - 1) messages of bytes / W.
double ring_allreduce_s(double bytes, int world, double latency_s, double bytes_per_s) {
  if (world <= 1) return 0.0;
  const double steps = 2.0 * (world - 1);
  return steps * latency_s + steps * (bytes / world) / bytes_per_s;
}

// The speed-up at `world` ranks over one, on paper (weak scaling: every
// rank keeps the share of the batch it had in the ranks phase, so the
// batch grows with the ranks, as it does with more actors). A rank's
// update is one rank's measured update divided by the phase's ranks, plus
// the collectives at the stated network's latency and bandwidth.
double projected_speedup(const RankFigures& f, double one_rank_s, int world,
                         const BenchLearnerArgs& a) {
  const double latency = a.net_latency_us * 1e-6, bandwidth = a.net_gbit * 1e9 / 8;
  const double bytes = 4.0 * static_cast<double>(f.parameters);
  const double comm = f.gradient_calls * ring_allreduce_s(bytes, world, latency, bandwidth) +
                      f.small_calls * ring_allreduce_s(16.0, world, latency, bandwidth);
  const double update_s = one_rank_s / f.world + comm;
  return static_cast<double>(world) / f.world * one_rank_s / update_s;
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
  publishers.stop(std::chrono::milliseconds(10000));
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
  int learners = 1;
  bool async = false;
  double wall_s = 0;           // learner's wall time at the last status
  uint64_t env_steps = 0;      // trained
  double env_steps_per_s = 0;  // from the first update on
  double transitions_per_s = 0;
  double success_rate = 0;
  uint64_t dropped = 0;
};

// The config with asynchronous collection: each actor collects up to
// ppo.max_policy_lag times (at least 2) per version. Written beside the
// config, so that paths in it still resolve; the caller removes it.
std::string write_async_config(const std::string& config, const RunSetup& setup) {
  graphprox::proto::RunConfig c;
  if (!google::protobuf::TextFormat::ParseFromString(read_file(config), &c))
    throw std::runtime_error("bench learner: " + config + " does not parse");
  c.mutable_actor()->set_collects_per_version(
      static_cast<uint32_t>(std::max(2, setup.ppo.max_policy_lag)));
  std::string out;
  google::protobuf::TextFormat::PrintToString(c, &out);
  const fs::path p = fs::path(config).parent_path() / (".bench-async-" + std::to_string(getpid()) +
                                                       "-" + fs::path(config).filename().string());
  write_file_atomically(p.string(), out);
  return p.string();
}

EndToEnd bench_end_to_end(const BenchLearnerArgs& a, const RunSetup& setup, int actors,
                          int learners, const std::string& config, uint32_t domain) {
  const fs::path dir =
      fs::temp_directory_path() / ("graphprox-bench-learner-" + std::to_string(getpid()) + "-" +
                                   std::to_string(actors) + "x" + std::to_string(learners));
  fs::remove_all(dir);
  ChildProcess train(
      {own_executable_dir() + "/graphprox", "train", "--config", config, "--actors",
       std::to_string(actors), "--learners", std::to_string(learners), "--run-dir", dir.string(),
       "--max-wall", std::to_string(a.e2e_seconds)},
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
  e.learners = learners;
  e.async = config != a.config;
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

void write_json(const BenchLearnerArgs& a, const TrainFigures& t, const RankFigures& ranks,
                const IngestFigures& raw, const IngestFigures& full,
                const std::vector<EndToEnd>& e2e) {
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
  if (ranks.world > 1) {
    w.key("ranks").begin_object();
    w.key("ranks").value(ranks.world).key("update_s").value(ranks.update_s);
    w.key("transitions_per_s").value(t.transitions / ranks.update_s);
    w.key("collective_s").value(ranks.collective_s).key("compute_s").value(ranks.compute_s());
    w.key("communication_to_computation").value(ranks.collective_s / ranks.compute_s());
    w.key("gradient_allreduces").value(ranks.gradient_calls);
    w.key("gradient_allreduce_alone_s").value(ranks.gradient_allreduce_s);
    w.key("small_allreduces").value(ranks.small_calls);
    w.key("parameters").value(static_cast<long long>(ranks.parameters));
    w.key("network").begin_object();
    w.key("latency_us").value(a.net_latency_us).key("gbit_per_s").value(a.net_gbit);
    w.end_object();
    w.key("projected_speedup").begin_object();
    for (const int n : {2, 8, 32})
      w.key(std::to_string(n)).value(projected_speedup(ranks, t.update_s, n, a));
    w.end_object();
    w.end_object();
  }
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
    w.begin_object().key("actors").value(e.actors).key("learners").value(e.learners);
    w.key("async").value(e.async).key("wall_s").value(e.wall_s);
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
    if (!a.json_path.empty()) write_json(a, t, {}, {}, {}, {});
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
  RankFigures ranks;
  if (a.learners > 1) {
    try {
      ranks = bench_ranks(a, setup, chunks, file);
    } catch (...) {
      fs::remove(file);
      throw;
    }
    std::printf(
        "ranks   %d learner ranks (processes, Gloo on 127.0.0.1), the same %d chunks dealt among "
        "them: %.2f s per update = %.0f robot-transitions/s (1 rank: %.2f s)\n",
        ranks.world, t.chunks, ranks.update_s, t.transitions / ranks.update_s, t.update_s);
    std::printf(
        "ranks   collectives %.3f s per update (%d gradient all-reduces of %lld floats, %d "
        "small; waiting for the other rank included), computation %.3f s: communication / "
        "computation %.3f; one gradient all-reduce alone %.2f ms\n",
        ranks.collective_s, ranks.gradient_calls, static_cast<long long>(ranks.parameters),
        ranks.small_calls, ranks.compute_s(), ranks.collective_s / ranks.compute_s(),
        1e3 * ranks.gradient_allreduce_s);
    std::printf(
        "ranks   projected on a %.0f Gbit/s, %.0f us network (ring all-reduce; each rank keeps "
        "its share, so the batch grows with the ranks): speed-up %.1fx at 8 ranks, %.1fx at 32\n",
        a.net_gbit, a.net_latency_us, projected_speedup(ranks, t.update_s, 8, a),
        projected_speedup(ranks, t.update_s, 32, a));
    std::fflush(stdout);
  }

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
  const auto end_to_end = [&](int actors, int learners, const std::string& config) {
    e2e.push_back(bench_end_to_end(a, setup, actors, learners, config, domain));
    const EndToEnd& e = e2e.back();
    std::printf(
        "train   %d actor%s, %d learner%s, %s, %.0f s: %llu env steps, %.0f env-steps/s = %.0f "
        "robot-transitions/s trained, success %.1f%%, %llu dropped\n",
        e.actors, e.actors == 1 ? " " : "s", e.learners, e.learners == 1 ? " " : "s",
        e.async ? "async" : "sync ", e.wall_s, static_cast<unsigned long long>(e.env_steps),
        e.env_steps_per_s, e.transitions_per_s, e.success_rate,
        static_cast<unsigned long long>(e.dropped));
    std::fflush(stdout);
  };
  if (a.e2e_seconds > 0) {
    for (int n : a.actors) end_to_end(n, 1, a.config);
    if (a.compare_actors > 0) {
      const std::string async = write_async_config(a.config, setup);
      try {
        end_to_end(a.compare_actors, 1, async);
        if (a.learners > 1) {
          end_to_end(a.compare_actors, a.learners, a.config);
          end_to_end(a.compare_actors, a.learners, async);
        }
      } catch (...) {
        fs::remove(async);
        throw;
      }
      fs::remove(async);
    }
  }
  if (!a.json_path.empty()) write_json(a, t, ranks, raw, full, e2e);
  return 0;
}

// One learner rank of the ranks phase (bench_ranks).
int run_rank_child(const BenchLearnerArgs& a) {
  configure_torch_runtime(1);
  std::string config = a.config;
  const RunSetup setup = load_bench_setup(config).run;
  const std::vector<TrajectoryChunk> chunks = read_chunks(a.publisher.chunks_file);
  FloorCache floors;
  const RolloutBatch batch = batch_of(setup, share_of(chunks, a.rank_child, a.learners), floors);
  torch::manual_seed(setup.seed);  // the same initial weights on every rank
  const ActorCritic model = make_model(setup.model);
  RankOptions o;
  o.rank = a.rank_child;
  o.world_size = a.learners;
  o.rendezvous = a.rendezvous;
  LearnerRanks ranks(o);
  PpoTrainer trainer(model, setup.map, setup.ppo, setup.seed, setup.model.features);
  trainer.set_imitation(setup.imitation);
  trainer.set_reducer(&ranks);
  trainer.update(batch);  // warm up
  std::vector<double> times, collectives;
  for (int i = 0; i < a.updates; ++i) {
    const auto t0 = Clock::now();
    trainer.update(batch);
    times.push_back(seconds_since(t0));
    collectives.push_back(trainer.timing().allreduce_s);
  }
  // The gradient all-reduce alone, back to back (no rank waits for another's computation).
  constexpr int kAlone = 20;
  ranks.take_seconds();
  for (int i = 0; i < kAlone; ++i) ranks.sum_gradients(model->parameters());
  const double alone_s = ranks.take_seconds() / kAlone;
  if (a.rank_child == 0)
    std::printf("rank-figures %.6f %.6f %.6f\n", median(times), median(collectives), alone_s);
  std::fflush(stdout);
  return 0;
}

}  // namespace

int run_bench_learner(const BenchLearnerArgs& args) {
  if (args.rank_child >= 0) return run_rank_child(args);
  if (!args.publish) return bench(args);
  PublisherArgs p = args.publisher;
  p.config = args.config;
  p.seconds = args.ingest_seconds;
  return publish_chunks(p);
}

}  // namespace gp::bench
