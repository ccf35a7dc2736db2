#include "planners/cbs.h"

#include <algorithm>
#include <chrono>
#include <deque>
#include <unordered_map>

#include "planners/cbs_conflicts.h"
#include "planners/cbs_constraints.h"
#include "planners/cbs_low_level.h"
#include "planners/distance_table.h"

namespace gp {
namespace {

using cbs::Cardinality;
using cbs::Conflict;
using cbs::ConflictType;
using cbs::Constraint;
using cbs::Path;

constexpr int kMaxConflictsPerPair = 4;

// A node of the constraint tree. A node sets the path of one robot (the root
// sets all); every other path is inherited from the nearest ancestor that set
// it, so a node costs one path, not n.
struct CtNode {
  int32_t parent = -1;
  int32_t depth = 0;
  int32_t agent = -1;  // robot whose path this node sets; -1 for the root
  bool has_constraint = false;
  bool evaluated = false;  // h and cardinalities computed
  Constraint constraint{};
  Path path;
  int64_t g = 0;  // sum of costs
  int64_t h = 0;  // admissible estimate of the cost still to come
  std::vector<Conflict> conflicts;
};

class Search {
 public:
  Search(std::shared_ptr<const GridMap> map, const Task& task, const PlannerLimits& limits)
      : map_(std::move(map)),
        task_(task),
        limits_(limits),
        n_(task.num_robots()),
        deadline_(limits.time_limit_s),
        astar_(*map_),
        distances_(map_) {}

  PlanResult run();

 private:
  int64_t f(const CtNode& x) const { return x.g + x.h; }
  // The paths in force at node `id`.
  void collect_paths(int id, std::vector<const Path*>& paths) const;
  std::vector<Constraint> constraints_of(int id, int agent) const;
  cbs::SearchProblem problem(int agent, const cbs::ConstraintTable& ct,
                             const cbs::ConflictAvoidanceTable* cat) {
    cbs::SearchProblem p;
    p.start = task_.starts[agent];
    p.goal = task_.goals[agent];
    p.h = &distances_.to(p.goal);
    p.constraints = &ct;
    p.cat = cat;
    p.max_t = limits_.max_steps;
    return p;
  }
  bool evaluate(int id, const std::vector<const Path*>& paths);
  int last_constrained(int id, int agent) const;
  bool worse(int32_t a, int32_t b) const;  // for the open list's heap
  void push(int id);
  int pop();
  bool over_budget() const {
    return static_cast<int64_t>(nodes_.size()) >= limits_.max_nodes ||
           memory_bytes_ > kMemoryBudgetBytes;
  }
  PlanResult fail(PlanResult r, const std::string& why) {
    r.solved = false;
    r.message = why;
    return r;
  }

  static constexpr int64_t kMemoryBudgetBytes = int64_t{6} << 30;
  static constexpr size_t kMaxCachedMdds = 200000;

  std::shared_ptr<const GridMap> map_;
  const Task& task_;
  PlannerLimits limits_;
  int n_;
  cbs::Deadline deadline_;
  cbs::SpaceTimeAStar astar_;
  DistanceCache distances_;
  std::deque<CtNode> nodes_;  // a deque: paths are referenced while nodes are added
  std::vector<Path> root_paths_;
  std::vector<int32_t> open_;
  int64_t memory_bytes_ = 0;
  cbs::ConflictAvoidanceTable cat_;
  std::unordered_map<uint64_t, cbs::Mdd> mdd_cache_;
};

void Search::collect_paths(int id, std::vector<const Path*>& paths) const {
  paths.assign(n_, nullptr);
  int missing = n_;
  for (int x = id; x >= 0 && missing > 0; x = nodes_[x].parent) {
    const CtNode& node = nodes_[x];
    if (node.agent >= 0 && !paths[node.agent]) {
      paths[node.agent] = &node.path;
      --missing;
    }
  }
  for (int i = 0; i < n_; ++i) {
    if (!paths[i]) paths[i] = &root_paths_[i];
  }
}

std::vector<Constraint> Search::constraints_of(int id, int agent) const {
  std::vector<Constraint> out;
  for (int x = id; x >= 0; x = nodes_[x].parent) {
    const CtNode& node = nodes_[x];
    if (node.has_constraint && node.constraint.agent == agent) out.push_back(node.constraint);
  }
  return out;
}

// Open list order: lowest f, then fewest conflicts, then deepest.
bool Search::worse(int32_t a, int32_t b) const {
  const CtNode &x = nodes_[a], &y = nodes_[b];
  if (f(x) != f(y)) return f(x) > f(y);
  if (x.conflicts.size() != y.conflicts.size()) return x.conflicts.size() > y.conflicts.size();
  return x.depth < y.depth;
}

void Search::push(int id) {
  open_.push_back(id);
  std::push_heap(open_.begin(), open_.end(), [this](int32_t a, int32_t b) { return worse(a, b); });
}

int Search::pop() {
  std::pop_heap(open_.begin(), open_.end(), [this](int32_t a, int32_t b) { return worse(a, b); });
  const int id = open_.back();
  open_.pop_back();
  return id;
}

// Classifies the node's conflicts with MDDs and sets h to the CG heuristic.
// Returns false if the deadline passed.
int Search::last_constrained(int id, int agent) const {
  for (int x = id; x >= 0; x = nodes_[x].parent) {
    const CtNode& node = nodes_[x];
    if (node.has_constraint && node.constraint.agent == agent) return x;
  }
  return -1;
}

bool Search::evaluate(int id, const std::vector<const Path*>& paths) {
  CtNode& node = nodes_[id];
  // A robot's MDD depends only on its constraints and its cost; both are
  // fixed by the nearest ancestor that constrained it (a bypass keeps the
  // cost), so MDDs are cached under that ancestor.
  if (mdd_cache_.size() > kMaxCachedMdds) mdd_cache_.clear();
  const auto mdd_of = [&](int agent) -> const cbs::Mdd& {
    const int owner = last_constrained(id, agent);
    const uint64_t key = (static_cast<uint64_t>(owner + 1) << 32) | static_cast<uint32_t>(agent);
    auto it = mdd_cache_.find(key);
    if (it != mdd_cache_.end()) return it->second;
    cbs::ConstraintTable ct;
    ct.build(map_->num_nodes(), task_.goals[agent], constraints_of(id, agent));
    cbs::Mdd& mdd = mdd_cache_[key];
    const int cost = static_cast<int>(paths[agent]->size()) - 1;
    cbs::build_mdd(*map_, problem(agent, ct, nullptr), cost, mdd);
    return mdd;
  };
  std::vector<std::pair<int, int>> cardinal_pairs;
  for (Conflict& c : node.conflicts) {
    if (deadline_.expired()) return false;
    bool card_a = false, card_b = false;
    const cbs::Mdd& ma = mdd_of(c.a);
    const cbs::Mdd& mb = mdd_of(c.b);
    switch (c.type) {
      case ConflictType::kVertex:
        card_a = ma.single(c.t, c.v);
        card_b = mb.single(c.t, c.v);
        break;
      case ConflictType::kEdge:
        card_a = ma.single(c.t - 1, c.v) && ma.single(c.t, c.u);
        card_b = mb.single(c.t - 1, c.u) && mb.single(c.t, c.v);
        break;
      case ConflictType::kTarget: {
        card_a = true;  // a must arrive after t > its current arrival
        const int cost_b = static_cast<int>(mb.levels.size()) - 1;
        for (int t = c.t; t <= cost_b && !card_b; ++t) card_b = mb.single(t, c.v);
        break;
      }
    }
    c.cardinality = card_a && card_b   ? Cardinality::kCardinal
                    : card_a || card_b ? Cardinality::kSemiCardinal
                                       : Cardinality::kNonCardinal;
    if (c.cardinality == Cardinality::kCardinal) cardinal_pairs.emplace_back(c.a, c.b);
  }
  node.h = std::max<int64_t>(node.h, cbs::vertex_cover_bound(std::move(cardinal_pairs)));
  node.evaluated = true;
  return true;
}

PlanResult Search::run() {
  const auto started = std::chrono::steady_clock::now();
  PlanResult result;
  const auto finish = [&](PlanResult r) {
    r.solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    r.nodes_generated = static_cast<int64_t>(nodes_.size());
    return r;
  };
  cat_.reset(map_->num_nodes());
  // Root: each robot's shortest path, avoiding the earlier ones where free.
  root_paths_.assign(n_, {});
  CtNode root;
  for (int i = 0; i < n_; ++i) {
    cbs::ConstraintTable ct;
    ct.build(map_->num_nodes(), task_.goals[i], {});
    if (!astar_.search(problem(i, ct, &cat_), deadline_, root_paths_[i])) {
      result.timed_out = deadline_.expired_now();
      return finish(fail(result, result.timed_out
                                     ? "time limit while planning the root"
                                     : "robot " + std::to_string(i) +
                                           " cannot reach its goal within " +
                                           std::to_string(limits_.max_steps) + " steps"));
    }
    cat_.add(root_paths_[i], task_.goals[i]);
    root.g += static_cast<int64_t>(root_paths_[i].size()) - 1;
  }
  for (int i = 0; i < n_; ++i) {
    for (int j = i + 1; j < n_; ++j) {
      cbs::find_conflicts(i, root_paths_[i], j, root_paths_[j], kMaxConflictsPerPair,
                          root.conflicts);
    }
  }
  nodes_.push_back(std::move(root));
  push(0);

  std::vector<const Path*> paths;
  while (!open_.empty()) {
    if (deadline_.expired_now()) {
      result.timed_out = true;
      return finish(fail(result, "time limit of " + std::to_string(limits_.time_limit_s) + " s"));
    }
    if (over_budget()) {
      return finish(fail(result, "node budget reached (" + std::to_string(nodes_.size()) +
                                     " nodes, ~" + std::to_string(memory_bytes_ >> 20) + " MiB)"));
    }
    const int id = pop();
    collect_paths(id, paths);
    if (nodes_[id].conflicts.empty()) {
      result.solved = true;
      for (const Path* p : paths) result.plan.paths.push_back(*p);
      result.message = "optimal sum of costs " + std::to_string(nodes_[id].g) + ", " +
                       std::to_string(result.nodes_expanded) + " nodes expanded";
      return finish(result);
    }
    if (!nodes_[id].evaluated) {
      const int64_t before = f(nodes_[id]);
      if (!evaluate(id, paths)) continue;  // deadline: caught at the loop head
      if (f(nodes_[id]) > before) {
        push(id);
        continue;
      }
    }
    ++result.nodes_expanded;
    // Resolve the most constraining conflict: cardinal first, then earliest.
    const CtNode& parent = nodes_[id];
    const Conflict chosen = *std::min_element(parent.conflicts.begin(), parent.conflicts.end(),
                                              [](const Conflict& x, const Conflict& y) {
                                                if (x.cardinality != y.cardinality)
                                                  return x.cardinality < y.cardinality;
                                                return x.t < y.t;
                                              });
    Constraint split_constraints[2];
    cbs::split(chosen, split_constraints[0], split_constraints[1]);

    cat_.reset(map_->num_nodes());
    for (int i = 0; i < n_; ++i) cat_.add(*paths[i], task_.goals[i]);
    int children[2] = {-1, -1};
    bool bypassed = false;
    for (int side = 0; side < 2 && !bypassed; ++side) {
      const Constraint& added = split_constraints[side];
      const int agent = added.agent;
      std::vector<Constraint> cs = constraints_of(id, agent);
      cs.push_back(added);
      cbs::ConstraintTable ct;
      ct.build(map_->num_nodes(), task_.goals[agent], cs);
      cat_.remove(*paths[agent], task_.goals[agent]);
      Path path;
      const bool found = astar_.search(problem(agent, ct, &cat_), deadline_, path);
      cat_.add(*paths[agent], task_.goals[agent]);
      if (!found) continue;  // no path under these constraints (or the deadline)

      CtNode child;
      child.parent = id;
      child.depth = nodes_[id].depth + 1;
      child.agent = agent;
      child.has_constraint = true;
      child.constraint = added;
      const int64_t old_cost = static_cast<int64_t>(paths[agent]->size()) - 1;
      const int64_t new_cost = static_cast<int64_t>(path.size()) - 1;
      child.g = nodes_[id].g - old_cost + new_cost;
      for (const Conflict& c : nodes_[id].conflicts) {
        if (c.a != agent && c.b != agent) child.conflicts.push_back(c);
      }
      for (int j = 0; j < n_; ++j) {
        if (j != agent)
          cbs::find_conflicts(agent, path, j, *paths[j], kMaxConflictsPerPair, child.conflicts);
      }
      child.path = std::move(path);
      if (new_cost == old_cost && child.conflicts.size() < nodes_[id].conflicts.size()) {
        // Bypass: same cost, fewer conflicts, and valid under the parent's
        // constraints too; keep it as the parent's path instead of splitting.
        child.has_constraint = false;
        child.h = nodes_[id].h;
        child.evaluated = false;
        for (int& other : children) other = -1;
        bypassed = true;
      } else {
        child.h = std::max<int64_t>(0, f(nodes_[id]) - child.g);
      }
      memory_bytes_ += static_cast<int64_t>(sizeof(CtNode) + child.path.size() * sizeof(int32_t) +
                                            child.conflicts.size() * sizeof(Conflict));
      nodes_.push_back(std::move(child));
      children[side] = static_cast<int>(nodes_.size()) - 1;
    }
    if (deadline_.expired_now()) continue;  // a child may be missing because of the deadline
    for (int c : children) {
      if (c >= 0) push(c);
    }
    // The expanded node's conflicts are no longer needed.
    memory_bytes_ -= static_cast<int64_t>(nodes_[id].conflicts.size() * sizeof(Conflict));
    std::vector<Conflict>().swap(nodes_[id].conflicts);
  }
  return finish(fail(result, "no solution: every branch is infeasible within " +
                                 std::to_string(limits_.max_steps) + " steps"));
}

}  // namespace

PlanResult CbsPlanner::solve(std::shared_ptr<const GridMap> map, const Task& task,
                             const PlannerLimits& limits) {
  Search search(std::move(map), task, limits);
  return search.run();
}

}  // namespace gp
