#include "planners/lacam.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <numeric>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "planners/distance_table.h"
#include "planners/plan_refiner.h"
#include "planners/scatter_paths.h"
#include "util/rng.h"

namespace gp {
namespace {

using Clock = std::chrono::steady_clock;
using Config = std::vector<int32_t>;
constexpr int kGenerators = 10;
// Scatter paths may be this many steps longer than shortest (lacam3's
// SCATTER_MARGIN), and take at most this share of the time limit.
constexpr int kScatterMargin = 10;
constexpr double kScatterTimeShare = 0.5;

struct ConfigHash {
  size_t operator()(const Config& q) const {
    uint64_t h = 1469598103934665603ull;  // FNV-1a over the nodes
    for (const int32_t v : q) h = (h ^ static_cast<uint32_t>(v)) * 1099511628211ull;
    return static_cast<size_t>(h);
  }
};

// A constraint chain: robot `who` goes to `where`, then its parent's
// constraint, up to the root (who = -1). depth = constraints in the chain.
struct Constraint {
  const Constraint* parent = nullptr;
  int who = -1, where = -1, depth = 0;
};

struct Node {
  Config q;
  Node* parent = nullptr;
  // LaCAM*: cost from the start along parent links (sum of costs so far),
  // the sum of distances to the goals, and the known successors.
  int64_t g = 0, h = 0;
  std::vector<Node*> neighbours;
  std::vector<float> preference;          // LacamPreferences' output, when given
  std::vector<double> priority;           // LaCAM's: grows while a robot is off its goal
  std::vector<int32_t> order;             // robots by decreasing priority
  std::deque<const Constraint*> pending;  // the constraint tree, breadth first
};

class Search {
 public:
  Search(std::shared_ptr<const GridMap> map, const Task& task, uint64_t seed, bool standard,
         bool anytime, const LacamPreferences& preferences)
      : map_(*map),
        map_ptr_(map),
        cache_(map),
        task_(task),
        n_(task.num_robots()),
        standard_(standard),
        anytime_(anytime),
        preferences_(preferences),
        rng_(seed) {
    dist_.reserve(static_cast<size_t>(n_));
    for (int i = 0; i < n_; ++i) dist_.push_back(&cache_.to(task.goals[i]));
    next_.assign(static_cast<size_t>(n_), -1);
    occ_now_.assign(static_cast<size_t>(map_.num_nodes()), -1);
    occ_next_.assign(static_cast<size_t>(map_.num_nodes()), -1);
    seen_.assign(static_cast<size_t>(map_.num_nodes()), 0);
    wall_.assign(static_cast<size_t>(map_.num_nodes()), 0);
    component_.assign(static_cast<size_t>(map_.num_nodes()), 0);
  }

  PlanResult run(const PlannerLimits& limits) {
    const auto start = Clock::now();
    const auto seconds = [&] {
      return std::chrono::duration<double>(Clock::now() - start).count();
    };
    PlanResult r;
    for (int i = 0; i < n_; ++i) {
      if ((*dist_[i])[task_.starts[i]] == kUnreachable) {
        r.message = "no solution: robot " + std::to_string(i) + " cannot reach its goal";
        r.solve_s = seconds();
        return r;
      }
    }
    if (walls_off(Config(static_cast<size_t>(n_), -1), task_.starts)) {
      r.message = "no solution: robots that start on their goals wall another robot off";
      r.solve_s = seconds();
      return r;
    }
    scatter_ = std::make_unique<ScatterPaths>(map_, task_, dist_, rng_.next(), kScatterMargin,
                                              kScatterTimeShare * limits.time_limit_s);
    std::vector<Node*> open = {make_node(task_.starts, nullptr)};
    Config next_q(static_cast<size_t>(n_));
    Node* goal = nullptr;  // the goal configuration, once reached
    int64_t first_cost = -1;
    int improvements = 0;
    // LaCAM*'s own search gets half the time left after the first plan; the
    // plan refiner the rest.
    double search_until = limits.time_limit_s;
    while (!open.empty()) {
      const bool out_of_time = (r.nodes_expanded & 255) == 0 && seconds() >= search_until;
      const bool out_of_nodes = static_cast<int64_t>(explored_.size()) >= limits.max_nodes;
      if (out_of_time || out_of_nodes) {
        if (!goal) {
          r.timed_out = true;
          r.message =
              out_of_time
                  ? "time limit after " + std::to_string(explored_.size()) + " configurations"
                  : "node limit: " + std::to_string(explored_.size()) + " configurations";
        }
        break;
      }
      Node* node = open.back();
      if (goal && node->g + node->h >= goal->g) {  // cannot lead to a cheaper plan
        open.pop_back();
        continue;
      }
      if (!goal && node->q == task_.goals) {
        goal = node;
        first_cost = goal->g;
        if (!anytime_) break;
        search_until = seconds() + 0.5 * (limits.time_limit_s - seconds());
        continue;
      }
      if (node->pending.empty()) {
        open.pop_back();
        continue;
      }
      ++r.nodes_expanded;
      const Constraint* c = node->pending.front();
      node->pending.pop_front();
      if (c->depth < n_) expand(*node, c);
      if (!generate_best(*node, c, next_q)) continue;
      auto found = explored_.find(next_q);
      if (found != explored_.end()) {
        const int64_t before = goal ? goal->g : 0;
        rewrite(node, found->second, goal, open);
        if (goal && goal->g < before) ++improvements;
        open.push_back(found->second);  // visited again: its next constraint is tried
        continue;
      }
      if (dead_.count(next_q)) continue;
      if (walls_off(node->q, next_q)) {
        dead_.insert(next_q);
        continue;
      }
      ++r.nodes_generated;
      open.push_back(make_node(next_q, node));
    }
    if (goal) {
      r.plan = backtrack(goal);
      r.solved = r.plan.makespan() <= limits.max_steps;
      if (!r.solved) {
        r.timed_out = true;
        r.message = "solution of " + std::to_string(r.plan.makespan()) + " steps exceeds " +
                    std::to_string(limits.max_steps);
      } else if (anytime_) {
        r.message = "steps off goals " + std::to_string(first_cost) + " first, " +
                    std::to_string(goal->g) + " after " + std::to_string(improvements) +
                    " improvements";
        if (open.empty()) {
          r.message += " (optimal: search exhausted)";
        } else {
          const RefineStats s =
              refine_plan(map_, task_, dist_, standard_ ? GoalRule::kStandard : GoalRule::kStay,
                          limits.max_steps, rng_.next(), limits.time_limit_s - seconds(), r.plan);
          r.message += "; refined: sum of costs " + std::to_string(s.cost_before) + " to " +
                       std::to_string(s.cost_after) + " (" + std::to_string(s.accepted) + " of " +
                       std::to_string(s.neighbourhoods) + " neighbourhoods kept)";
        }
      }
    } else if (!r.timed_out) {
      r.message = "no solution: every reachable configuration (" +
                  std::to_string(explored_.size()) + ") searched";
    }
    r.solve_s = seconds();
    return r;
  }

 private:
  // On its goal for good (the stay rule); never under the standard rule.
  bool done(int i, const Config& q) const { return !standard_ && q[i] == task_.goals[i]; }

  // Robots that are not on their goal at both ends of the step: its cost.
  int64_t edge_cost(const Config& from, const Config& to) const {
    int64_t cost = 0;
    for (int i = 0; i < n_; ++i) cost += from[i] != task_.goals[i] || to[i] != task_.goals[i];
    return cost;
  }

  // LaCAM*: `from` reached the known configuration `to`. Shorter routes it
  // opens are propagated through the known successors (Dijkstra over the
  // explored graph); nodes that became cheaper than the best plan are
  // searched again.
  void rewrite(Node* from, Node* to, const Node* goal, std::vector<Node*>& open) {
    if (std::find(from->neighbours.begin(), from->neighbours.end(), to) == from->neighbours.end())
      from->neighbours.push_back(to);
    if (!anytime_) return;
    std::deque<Node*> queue = {from};
    while (!queue.empty()) {
      Node* n = queue.front();
      queue.pop_front();
      for (Node* m : n->neighbours) {
        const int64_t g = n->g + edge_cost(n->q, m->q);
        if (g >= m->g) continue;
        m->g = g;
        m->parent = n;
        queue.push_back(m);
        if (goal && m->g + m->h < goal->g) open.push_back(m);
      }
    }
  }

  Node* make_node(const Config& q, Node* parent) {
    nodes_.push_back(std::make_unique<Node>());
    Node* node = nodes_.back().get();
    node->q = q;
    node->parent = parent;
    if (parent) {
      node->g = parent->g + edge_cost(parent->q, q);
      parent->neighbours.push_back(node);
      node->neighbours.push_back(parent);
    }
    for (int i = 0; i < n_; ++i) node->h += (*dist_[i])[q[i]];
    // Priorities after LaCAM's: at the start the distance to the goal
    // (scaled below 1); then +1 for every step that brought the robot no
    // closer to its goal, back to the fraction when it got closer (LaCAM
    // resets on the goal, where our robots stop for good: this way a robot
    // kept from its goal rises until it is let through). Robots decide in
    // decreasing priority.
    node->priority.resize(static_cast<size_t>(n_));
    for (int i = 0; i < n_; ++i) {
      const int32_t d = (*dist_[i])[q[i]];
      if (!parent) {
        node->priority[i] = d / (static_cast<double>(map_.num_nodes()) + 1.0);
      } else {
        const double p = parent->priority[i];
        const bool closer = !standard_ && d < (*dist_[i])[parent->q[i]];
        node->priority[i] = d > 0 && !closer ? p + 1.0 : p - std::floor(p);
      }
    }
    node->order.resize(static_cast<size_t>(n_));
    std::iota(node->order.begin(), node->order.end(), 0);
    std::stable_sort(node->order.begin(), node->order.end(),
                     [&](int a, int b) { return node->priority[a] > node->priority[b]; });
    if (preferences_) {
      std::vector<uint8_t> done_flags(static_cast<size_t>(n_));
      std::vector<float> priority(node->priority.begin(), node->priority.end());
      for (int i = 0; i < n_; ++i) done_flags[i] = done(i, q);
      node->preference.assign(static_cast<size_t>(n_) * kNumActions, 0.0f);
      preferences_(map_ptr_, q, task_.goals, done_flags, priority, node->preference.data());
    }
    constraints_.push_back(std::make_unique<Constraint>());
    node->pending.push_back(constraints_.back().get());
    explored_.emplace(node->q, node);
    return node;
  }

  // Under the stay rule a robot that arrives is a wall for good: true when
  // the robots done in `q` (some of them new since `before`) cut a robot
  // that is not done off from its goal. Such a configuration has no
  // solution below it, and the search would spend its time exhausting it.
  bool walls_off(const Config& before, const Config& q) {
    bool arrived = false;
    for (int i = 0; i < n_ && !arrived; ++i) arrived = done(i, q) && !done(i, before);
    return arrived && cuts_off(q, -1);
  }

  // Whether the robots done in `q`, and robot `arriving` on its goal too
  // (-1: none), wall a robot that is not done off from its goal.
  bool cuts_off(const Config& q, int arriving) {
    ++stamp_;
    if (stamp_ == 0) {  // wrapped around
      std::fill(seen_.begin(), seen_.end(), 0);
      std::fill(wall_.begin(), wall_.end(), 0);
      stamp_ = 1;
    }
    const auto parked = [&](int i) { return i == arriving || done(i, q); };
    for (int i = 0; i < n_; ++i)
      if (parked(i)) wall_[i == arriving ? task_.goals[i] : q[i]] = stamp_;
    // Flood from each robot that is not parked; its goal must be in its flood.
    for (int i = 0; i < n_; ++i) {
      if (parked(i) || seen_[q[i]] == stamp_) continue;
      ++flood_;
      queue_.assign(1, q[i]);
      seen_[q[i]] = stamp_;
      component_[q[i]] = flood_;
      for (size_t h = 0; h < queue_.size(); ++h) {
        for (int a = 1; a < kNumActions; ++a) {
          const int v = map_.next(queue_[h], a);
          if (v < 0 || seen_[v] == stamp_ || wall_[v] == stamp_) continue;
          seen_[v] = stamp_;
          component_[v] = flood_;
          queue_.push_back(v);
        }
      }
    }
    for (int i = 0; i < n_; ++i) {
      if (parked(i)) continue;
      const int g = task_.goals[i];
      if (seen_[g] != stamp_ || component_[g] != component_[q[i]]) return true;
    }
    return false;
  }

  // The constraint tree grows lazily: under `c`, one child per node the
  // next robot in order can take (only its own node for a done robot).
  void expand(Node& node, const Constraint* c) {
    const int i = node.order[static_cast<size_t>(c->depth)];
    int options[kNumActions];
    int count = 0;
    if (done(i, node.q)) {
      options[count++] = node.q[i];
    } else {
      for (int a = 0; a < kNumActions; ++a) {
        const int v = map_.next(node.q[i], a);
        if (v >= 0) options[count++] = v;
      }
      for (int k = count - 1; k > 0; --k) std::swap(options[k], options[rng_.below(k + 1)]);
    }
    for (int k = 0; k < count; ++k) {
      constraints_.push_back(
          std::make_unique<Constraint>(Constraint{c, i, options[k], c->depth + 1}));
      node.pending.push_back(constraints_.back().get());
    }
  }

  // kGenerators PIBT runs (random tie-breaking differs), keeping the one
  // with the lowest edge cost plus sum of distances, as lacam3 does: one run
  // often walks robots into each other where another lets them pass.
  bool generate_best(const Node& node, const Constraint* c, Config& out) {
    int64_t best = -1;
    for (int k = 0; k < kGenerators; ++k) {
      // With preferences the first run follows them (and wins ties); the
      // others break ties at random.
      guided_ = k == 0 && !node.preference.empty();
      if (!generate(node, c, candidate_)) continue;
      int64_t f = 0;
      for (int i = 0; i < n_; ++i) {
        const int g = task_.goals[i];
        f += (*dist_[i])[candidate_[i]] + (node.q[i] != g || candidate_[i] != g);
      }
      if (best < 0 || f < best) {
        best = f;
        out.swap(candidate_);
      }
    }
    return best >= 0;
  }

  // One PIBT step from node.q obeying the chain `c`; false when the
  // constraints conflict or PIBT finds no free node for a robot.
  bool generate(const Node& node, const Constraint* c, Config& out) {
    q_ = &node.q;
    node_ = &node;
    for (int i = 0; i < n_; ++i) occ_now_[node.q[i]] = i;
    bool ok = true;
    for (; c && c->who >= 0 && ok; c = c->parent) ok = reserve(c->who, c->where);
    for (int i = 0; i < n_ && ok; ++i) {
      if (done(i, node.q) && next_[i] < 0) ok = reserve(i, node.q[i]);
    }
    for (size_t k = 0; k < node.order.size() && ok; ++k) {
      const int i = node.order[k];
      if (next_[i] >= 0) continue;
      ok = pibt(i);  // false only when another robot holds its node
    }
    if (ok) out.assign(next_.begin(), next_.end());
    for (int i = 0; i < n_; ++i) {
      occ_now_[node.q[i]] = -1;
      if (next_[i] >= 0) occ_next_[next_[i]] = -1;
      next_[i] = -1;
    }
    return ok;
  }

  // Robot i to node v, unless another robot holds v next or the two would swap.
  bool reserve(int i, int v) {
    if (next_[i] >= 0) return next_[i] == v;  // constrained twice: the same node only
    if (occ_next_[v] >= 0) return false;
    const int j = occ_now_[v];
    if (j >= 0 && j != i && next_[j] == (*q_)[i]) return false;  // swap
    next_[i] = v;
    occ_next_[v] = i;
    return true;
  }

  // PIBT for robot i, as LaCAM's: true when it reserved a node to move to
  // (pushing the robot there, if undecided, out of the way); otherwise it
  // stays, taking its own node back from whoever reserved it (the robot that
  // pushed it, which then tries its next node), and false.
  bool pibt(int i) {
    const Config& q = *q_;
    int candidates[kNumActions];
    int count = 0;
    const std::vector<int32_t>& d = *dist_[i];
    if (!guided_) {  // by distance, ties at random
      for (int a = 0; a < kNumActions; ++a) {
        const int v = map_.next(q[i], a);
        if (v >= 0) candidates[count++] = v;
      }
      for (int k = count - 1; k > 0; --k) std::swap(candidates[k], candidates[rng_.below(k + 1)]);
      std::stable_sort(candidates, candidates + count, [&](int a, int b) { return d[a] < d[b]; });
    } else {  // by distance, ties by preference
      const float* preference = node_->preference.data() + i * kNumActions;
      double key[kNumActions];
      for (int a = 0; a < kNumActions; ++a) {
        const int v = map_.next(q[i], a);
        if (v < 0) continue;
        candidates[count] = v;
        key[count++] = d[v] - 0.5 * preference[a];
      }
      for (int k = 1; k < count; ++k) {  // insertion sort by key
        for (int j = k; j > 0 && key[j] < key[j - 1]; --j) {
          std::swap(key[j], key[j - 1]);
          std::swap(candidates[j], candidates[j - 1]);
        }
      }
    }
    // A robot on its scatter path tries the path's next node first.
    const int planned = scatter_->next(i, q[i]);
    for (int k = 1; k < count && planned >= 0; ++k) {
      if (candidates[k] == planned) std::rotate(candidates, candidates + k, candidates + k + 1);
    }
    // The swap operation: when going on would only push the robot ahead into
    // a dead end (or i must clear the way for one behind it), i backs away,
    // worst node first, and pulls that robot after it.
    const int partner = swap_partner(i, candidates[0]);
    if (partner >= 0) std::reverse(candidates, candidates + count);
    for (int k = 0; k < count; ++k) {
      const int v = candidates[k];
      if (occ_next_[v] >= 0) continue;
      const int j = occ_now_[v];
      if (j >= 0 && j != i && next_[j] == q[i]) continue;  // the two would swap
      // Under the stay rule arriving is for good: not while it would wall
      // another robot off from its goal (PibtStepper's goal rule, in short).
      if (!standard_ && v == task_.goals[i] && cuts_off(q, i)) continue;
      next_[i] = v;
      occ_next_[v] = i;
      if (j >= 0 && j != i && next_[j] < 0 && !pibt(j)) continue;  // j stays on v: try the next
      if (k == 0 && partner >= 0 && next_[partner] < 0 && occ_next_[q[i]] < 0 && v != q[partner] &&
          (standard_ || q[i] != task_.goals[partner] || !cuts_off(q, partner))) {
        next_[partner] = q[i];
        occ_next_[q[i]] = partner;
      }
      return true;
    }
    next_[i] = q[i];
    occ_next_[q[i]] = i;
    return false;
  }

  // A node the swap tests may ignore: a done robot's (a wall) or, under the
  // standard rule, a dead end whose robot rests on its goal there.
  bool ignorable(int u) const {
    const int r = occ_now_[u];
    if (r < 0) return false;
    if (done(r, *q_)) return true;
    if (task_.goals[r] != u) return false;
    int degree = 0;
    for (int a = 1; a < kNumActions; ++a) degree += map_.next(u, a) >= 0;
    return degree == 1;
  }

  // The ways on from `at` other than back to `from` and ignorable nodes:
  // their count, and one of them in *way.
  int ways_on(int at, int from, int* way) const {
    int ways = 0;
    for (int a = 1; a < kNumActions; ++a) {
      const int u = map_.next(at, a);
      if (u < 0 || u == from || ignorable(u)) continue;
      ++ways;
      *way = u;
    }
    return ways;
  }

  // Would `pusher` (on node `at`) pushing `puller` (ahead, on `ahead`) along
  // the corridor while pusher gets closer end with puller stuck, wanting back
  // past it? (After Okumura's PIBT with swaps in lacam3, AAMAS 2024.)
  bool swap_required(int pusher, int puller, int at, int ahead) const {
    const std::vector<int32_t>& dp = *dist_[pusher];
    const std::vector<int32_t>& dq = *dist_[puller];
    for (int guard = 0; dp[ahead] < dp[at] && guard < map_.num_nodes(); ++guard) {
      int way = -1;
      const int ways = ways_on(ahead, at, &way);
      if (ways >= 2) return false;  // puller can step aside there
      if (ways == 0) break;
      at = ahead;
      ahead = way;
    }
    return dq[at] < dq[ahead] && (dp[at] == 0 || dp[ahead] < dp[at]);
  }

  // Can the robot on `back` retreat from `front`, pulling the other one
  // along, until a side way lets the two pass?
  bool swap_possible(int front, int back) const {
    const int origin = front;
    for (int guard = 0; back != origin && guard < map_.num_nodes(); ++guard) {
      int way = -1;
      const int ways = ways_on(back, front, &way);
      if (ways >= 2) return true;
      if (ways == 0) return false;
      front = back;
      back = way;
    }
    return false;
  }

  // The robot i should pull after it instead of pushing on to `best`, or -1.
  int swap_partner(int i, int best) const {
    const Config& q = *q_;
    const int j = occ_now_[best];
    if (j >= 0 && j != i && next_[j] < 0 && !done(j, q) && swap_required(i, j, q[i], q[j]) &&
        swap_possible(q[j], q[i]))
      return j;
    if (best == q[i]) return -1;
    // Clearing the way: a robot behind i that needs i's node and beyond.
    for (int a = 1; a < kNumActions; ++a) {
      const int u = map_.next(q[i], a);
      if (u < 0) continue;
      const int k = occ_now_[u];
      // As lacam3: k may have decided already; i still backs away (k is not
      // pulled then). Requiring k undecided left 1-wide corridors livelocked.
      if (k < 0 || k == i || done(k, q) || q[k] == best) continue;
      if (swap_required(k, i, q[i], best) && swap_possible(best, q[i])) return k;
    }
    return -1;
  }

  // The configurations from the start to `goal`, as per-robot paths that
  // end where each robot first reaches its goal (it stays there).
  Plan backtrack(const Node* goal) const {
    std::vector<const Config*> configs;
    for (const Node* n = goal; n; n = n->parent) configs.push_back(&n->q);
    std::reverse(configs.begin(), configs.end());
    Plan plan;
    plan.paths.resize(static_cast<size_t>(n_));
    for (int i = 0; i < n_; ++i) {
      for (const Config* q : configs) {
        plan.paths[i].push_back((*q)[i]);
        if (!standard_ && (*q)[i] == task_.goals[i]) break;
      }
      // Under the standard rule a path ends at its last arrival.
      while (standard_ && plan.paths[i].size() > 1 &&
             plan.paths[i][plan.paths[i].size() - 2] == task_.goals[i])
        plan.paths[i].pop_back();
    }
    return plan;
  }

  const GridMap& map_;
  std::shared_ptr<const GridMap> map_ptr_;
  DistanceCache cache_;
  const Task& task_;
  const int n_;
  const bool standard_;
  const bool anytime_;  // LaCAM*: refine until the time limit or exhaustion
  const LacamPreferences& preferences_;
  const Node* node_ = nullptr;  // generate()'s node (its preferences)
  bool guided_ = false;         // this generate() follows node_'s preferences
  Rng rng_;
  std::vector<const std::vector<int32_t>*> dist_;
  std::unique_ptr<ScatterPaths> scatter_;  // built by run()
  std::vector<std::unique_ptr<Node>> nodes_;
  std::vector<std::unique_ptr<Constraint>> constraints_;
  std::unordered_map<Config, Node*, ConfigHash> explored_;
  std::unordered_set<Config, ConfigHash> dead_;  // configurations walls_off() refused
  // walls_off()'s scratch, per node: flood stamp, done robot there, flood id.
  std::vector<uint32_t> seen_, wall_;
  std::vector<int32_t> component_, queue_;
  uint32_t stamp_ = 0;
  int32_t flood_ = 0;
  // generate()'s scratch: the configuration it steps from, and reservations.
  const Config* q_ = nullptr;
  Config candidate_;
  std::vector<int32_t> next_, occ_now_, occ_next_;
};

}  // namespace

PlanResult LacamPlanner::solve(std::shared_ptr<const GridMap> map, const Task& task,
                               const PlannerLimits& limits) {
  check_planner_task(*map, task, "LacamPlanner");
  Search search(std::move(map), task, seed_, limits.goal_rule == GoalRule::kStandard, anytime_,
                preferences_);
  return search.run(limits);
}

}  // namespace gp
