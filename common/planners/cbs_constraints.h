#pragma once
// Constraints of Conflict-Based Search and the tables its low level reads.
// Internal to the CBS planner.

#include <chrono>
#include <cstdint>
#include <unordered_set>
#include <vector>

#include "warehouse/grid_map.h"

namespace gp::cbs {

using Path = std::vector<int32_t>;  // node at t = 0, 1, ...; the last node is the goal

enum class ConstraintKind : uint8_t {
  kVertex,     // the robot is not at `node` at time t
  kEdge,       // the robot does not move node -> to arriving at time t
  kAvoidFrom,  // the robot is not at `node` at any time >= t
};

struct Constraint {
  ConstraintKind kind;
  int32_t agent;
  int32_t node;
  int32_t to;
  int32_t t;
};

// One robot's constraints, indexed for the low-level search.
class ConstraintTable {
 public:
  void build(int num_nodes, int goal, const std::vector<Constraint>& constraints);

  bool vertex_blocked(int v, int t) const;
  bool edge_blocked(int from, int to, int t) const {
    return !edges_.empty() && edges_.count(edge_key(from, to, t)) > 0;
  }
  // The robot may end on its goal at time t (it stays there forever after).
  bool may_finish_at(int t) const { return t > last_goal_block_; }
  // Earliest time the goal may be reached.
  int earliest_finish() const { return last_goal_block_ + 1; }
  // After this time no constraint changes: the space is time-independent.
  int horizon() const { return horizon_; }

 private:
  uint64_t vertex_key(int v, int t) const { return static_cast<uint64_t>(t) * num_nodes_ + v; }
  uint64_t edge_key(int from, int to, int t) const {
    return (static_cast<uint64_t>(t) * num_nodes_ + from) * static_cast<uint64_t>(num_nodes_) + to;
  }
  int num_nodes_ = 0;
  std::vector<uint8_t> node_constrained_;  // any vertex or avoid constraint on the node
  int last_goal_block_ = -1;
  int horizon_ = 0;
  std::unordered_set<uint64_t> vertices_, edges_;
  std::vector<std::pair<int32_t, int32_t>> avoid_from_;  // (node, from time)
};

// How many other robots occupy (node, t), counting robots resting on their
// goal after their path ends. Used only to break ties.
class ConflictAvoidanceTable {
 public:
  void reset(int num_nodes);
  void add(const Path& path, int goal);
  void remove(const Path& path, int goal);
  int count(int v, int t) const {
    int c = t < horizon_ ? occupancy_[static_cast<size_t>(t) * num_nodes_ + v] : 0;
    return c + (resting_from_[v] <= t ? 1 : 0);
  }

 private:
  void grow(int horizon);
  int num_nodes_ = 0;
  int horizon_ = 0;
  std::vector<uint16_t> occupancy_;
  std::vector<int32_t> resting_from_;  // time a finished robot starts resting on the node
};

// A wall-clock deadline checked cheaply (the clock is read every 256 calls).
class Deadline {
 public:
  explicit Deadline(double seconds)
      : end_(std::chrono::steady_clock::now() +
             std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                 std::chrono::duration<double>(seconds))) {}
  bool expired() {
    if (expired_) return true;
    if ((++calls_ & 255) == 0) expired_ = std::chrono::steady_clock::now() >= end_;
    return expired_;
  }
  bool expired_now() {
    expired_ = expired_ || std::chrono::steady_clock::now() >= end_;
    return expired_;
  }

 private:
  std::chrono::steady_clock::time_point end_;
  uint32_t calls_ = 0;
  bool expired_ = false;
};

}  // namespace gp::cbs
