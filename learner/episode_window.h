#pragma once
// Rolling episode metrics for the status topic: the last `capacity` episodes
// the actors finished, summarised with the metric definitions of docs/design.md,
// "Metric definitions".

#include <cmath>
#include <cstdint>
#include <deque>

#include "wire.pb.h"

namespace gp {

struct EpisodeAverages {
  double success_rate = 0.0;      // percent of robots on their goal at the end
  double all_success_rate = 0.0;  // percent of episodes where every robot arrived
  double makespan = 0.0;
  double collisions = 0.0;
  double avg_path_length = 0.0;  // moves per arrived robot; NaN when none arrived
  double episode_return = 0.0;   // per robot
  double throughput = 0.0;       // lifelong goals reached per step (0 in classic runs)
  double walled_off = 0.0;       // robots walled off per one-shot episode
  size_t episodes = 0;
};

class EpisodeWindow {
 public:
  explicit EpisodeWindow(size_t capacity = 100) : capacity_(capacity ? capacity : 1) {}

  void add(const graphprox::proto::EpisodeSummary& e) {
    if (window_.size() == capacity_) window_.pop_front();
    window_.push_back(e);
    ++total_;
  }

  uint64_t total() const { return total_; }
  size_t size() const { return window_.size(); }
  const std::deque<graphprox::proto::EpisodeSummary>& recent() const { return window_; }
  // A resumed run: the window from a checkpoint, and the run's episode count.
  void restore(const google::protobuf::RepeatedPtrField<graphprox::proto::EpisodeSummary>& recent,
               uint64_t total) {
    window_.clear();
    for (const auto& e : recent) add(e);
    total_ = total;
  }

  // Success, makespan, walls and path over the one-shot episodes (a lifelong
  // episode's end is only its time limit), throughput over the lifelong ones;
  // collisions and return over all.
  EpisodeAverages averages() const {
    EpisodeAverages a;
    a.episodes = window_.size();
    if (window_.empty()) return a;
    uint64_t moves = 0, arrived = 0, goals = 0, steps = 0;
    size_t one_shot = 0;
    for (const auto& e : window_) {
      a.collisions += static_cast<double>(e.collisions());
      a.episode_return += e.mean_return();
      if (e.lifelong()) {
        goals += e.goals_reached();
        steps += e.steps();
        continue;
      }
      ++one_shot;
      a.success_rate += e.robots() ? 100.0 * e.arrived() / e.robots() : 0.0;
      a.all_success_rate += e.arrived() == e.robots() ? 100.0 : 0.0;
      a.makespan += e.makespan();
      a.walled_off += e.walled_off();
      moves += e.moves_of_arrived();
      arrived += e.arrived();
    }
    const double n = static_cast<double>(window_.size());
    const double m = one_shot ? static_cast<double>(one_shot) : 1.0;
    a.success_rate /= m;
    a.all_success_rate /= m;
    a.makespan /= m;
    a.walled_off /= m;
    a.collisions /= n;
    a.episode_return /= n;
    a.throughput = steps ? static_cast<double>(goals) / static_cast<double>(steps) : 0.0;
    a.avg_path_length = arrived ? static_cast<double>(moves) / static_cast<double>(arrived) : NAN;
    return a;
  }

 private:
  size_t capacity_;
  std::deque<graphprox::proto::EpisodeSummary> window_;
  uint64_t total_ = 0;
};

}  // namespace gp
