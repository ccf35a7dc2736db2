#include "planners/cbs_constraints.h"

#include <algorithm>
#include <limits>

namespace gp::cbs {

void ConstraintTable::build(int num_nodes, int goal, const std::vector<Constraint>& constraints) {
  num_nodes_ = num_nodes;
  last_goal_block_ = -1;
  horizon_ = 0;
  vertices_.clear();
  edges_.clear();
  avoid_from_.clear();
  node_constrained_.assign(num_nodes, 0);
  for (const Constraint& c : constraints) {
    horizon_ = std::max(horizon_, c.t + 1);
    if (c.kind != ConstraintKind::kEdge) node_constrained_[c.node] = 1;
    switch (c.kind) {
      case ConstraintKind::kVertex:
        vertices_.insert(vertex_key(c.node, c.t));
        if (c.node == goal) last_goal_block_ = std::max(last_goal_block_, c.t);
        break;
      case ConstraintKind::kEdge:
        edges_.insert(edge_key(c.node, c.to, c.t));
        break;
      case ConstraintKind::kAvoidFrom:
        avoid_from_.emplace_back(c.node, c.t);
        if (c.node == goal) last_goal_block_ = std::numeric_limits<int>::max() / 2;
        break;
    }
  }
}

bool ConstraintTable::vertex_blocked(int v, int t) const {
  if (!node_constrained_[v]) return false;
  for (const auto& [node, from] : avoid_from_) {
    if (node == v && t >= from) return true;
  }
  return !vertices_.empty() && vertices_.count(vertex_key(v, t)) > 0;
}

void ConflictAvoidanceTable::reset(int num_nodes) {
  num_nodes_ = num_nodes;
  horizon_ = 0;
  std::fill(occupancy_.begin(), occupancy_.end(), 0);  // keeps the storage
  resting_from_.assign(num_nodes, std::numeric_limits<int32_t>::max());
}

void ConflictAvoidanceTable::grow(int horizon) {
  if (horizon <= horizon_) return;
  const size_t needed = static_cast<size_t>(horizon) * num_nodes_;
  if (occupancy_.size() < needed) occupancy_.resize(needed, 0);
  horizon_ = horizon;
}

void ConflictAvoidanceTable::add(const Path& path, int goal) {
  grow(static_cast<int>(path.size()));
  for (size_t t = 0; t + 1 < path.size(); ++t) ++occupancy_[t * num_nodes_ + path[t]];
  resting_from_[goal] = static_cast<int32_t>(path.size()) - 1;
}

void ConflictAvoidanceTable::remove(const Path& path, int goal) {
  for (size_t t = 0; t + 1 < path.size(); ++t) --occupancy_[t * num_nodes_ + path[t]];
  resting_from_[goal] = std::numeric_limits<int32_t>::max();
}

}  // namespace gp::cbs
