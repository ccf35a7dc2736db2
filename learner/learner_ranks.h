#pragma once
// Data-parallel learner ranks on PyTorch's distributed engine (c10d):
// ProcessGroupGloo over a TCPStore rendezvous that rank 0 serves at
// --rendezvous HOST:PORT. Every rank trains its own share of the chunks;
// the PPO update sums gradients and loss statistics over the ranks
// (RankReducer), so every rank takes the same optimiser steps and holds the
// same parameters. The store also carries rank 0's starting state and the
// other ranks' per-update reports (learner/rank_reports.h).

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#include "learner/rank_reducer.h"

namespace gp {

struct RankOptions {
  int rank = 0;
  int world_size = 1;
  std::string rendezvous;             // HOST:PORT of rank 0's store; needed with world_size > 1
  std::string address = "127.0.0.1";  // this rank's address for Gloo's connections
  double timeout_s = 60.0;            // a collective or a store read waiting longer fails
};

// "HOST:PORT" split; throws InputError("--rendezvous", ...) naming the value.
std::pair<std::string, uint16_t> parse_rendezvous(const std::string& value);
// Throws InputError naming the flag for a rank outside 0..W-1, W < 1, or a
// missing --rendezvous with W > 1.
void check_rank_options(const RankOptions& options);

class LearnerRanks : public RankReducer {
 public:
  // Joins the group; returns once every rank has (or throws after the timeout).
  explicit LearnerRanks(const RankOptions& options);
  ~LearnerRanks() override;
  LearnerRanks(const LearnerRanks&) = delete;
  LearnerRanks& operator=(const LearnerRanks&) = delete;

  int rank() const override { return rank_; }
  int world_size() const override { return world_size_; }
  void sum(double* values, size_t count) override;
  void max(double* values, size_t count) override;
  void sum_gradients(const std::vector<torch::Tensor>& parameters) override;
  double take_seconds() override;

  // The rendezvous store: put() returns at once; get() waits for the key
  // (up to the timeout) and returns its bytes; take() also deletes it.
  void put(const std::string& key, const std::string& bytes);
  std::string get(const std::string& key);
  std::string take(const std::string& key);

 private:
  struct Group;
  void reduce(double* values, size_t count, bool max);

  int rank_, world_size_;
  std::unique_ptr<Group> group_;
  double seconds_ = 0.0;
};

}  // namespace gp
