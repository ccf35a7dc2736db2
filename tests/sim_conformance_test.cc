// Conformance suite for the simulator (after OpenSpiel's random-simulation
// tests): seeded random rollouts on several maps and rule variants, checking
// after every step, with code independent of the simulator's, that nothing
// overlaps, nobody swaps or jumps, blocked robots had a reason to be blocked,
// the collision count matches the intentions and the metrics add up; and that
// a replay from the same seed is identical.

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "sim/random_walk.h"
#include "sim/warehouse_sim.h"
#include "test_maps.h"
#include "util/rng.h"
#include "warehouse/movingai.h"
#include "warehouse/warehouse_generator.h"

namespace gp {
namespace {

struct Variant {
  std::string name;
  std::shared_ptr<const GridMap> map;
  int robots;
  SimConfig config;
};

std::shared_ptr<const GridMap> generated(int w, int h, int aisle) {
  WarehouseSpec s;
  s.width = w;
  s.height = h;
  s.aisle_width = s.cross_aisle_width = s.border_width = aisle;
  return std::make_shared<const GridMap>(generate_warehouse(s));
}

std::vector<Variant> variants() {
  const std::string data = GRAPHPROX_DATA_DIR;
  SimConfig short_limit;
  short_limit.max_steps = 120;
  SimConfig lifelong = short_limit;
  lifelong.lifelong_goals = true;
  return {
      {"warehouse40_30", generated(40, 40, 2), 30, short_limit},
      {"warehouse40_dense", generated(40, 40, 2), 400, short_limit},
      {"single_lane", generated(30, 20, 1), 60, short_limit},
      {"tiny_full", test::map_from_rows({"...", "...", "..."}), 8, short_limit},
      {"corridor", test::map_from_rows({"........"}), 4, short_limit},
      {"movingai_random",
       std::make_shared<const GridMap>(read_movingai_map(data + "/random-32-32-20.map")), 100,
       short_limit},
      {"movingai_warehouse",
       std::make_shared<const GridMap>(read_movingai_map(data + "/warehouse-10-20-10-2-1.map")),
       300, short_limit},
      {"lifelong", generated(20, 20, 2), 40, lifelong},
  };
}

// Actions: the random walk, but often "towards" a neighbour held by another
// robot, to provoke every kind of conflict.
void provoking_actions(const WarehouseSim& sim, Rng& rng, uint8_t* actions) {
  random_walk_actions(sim, rng, actions);
  const GridMap& m = sim.map();
  for (int i = 0; i < sim.num_robots(); ++i) {
    if (sim.done()[i] || rng.below(3) != 0) continue;
    for (int a = 1; a < kNumActions; ++a) {
      const int u = m.next(sim.positions()[i], a);
      if (u >= 0 && sim.robot_at(u) >= 0) actions[i] = static_cast<uint8_t>(a);
    }
  }
  if (rng.below(50) == 0)
    actions[0] = static_cast<uint8_t>(rng.below(kNumActions));  // maybe illegal
}

// How often each rule fired, so the suite can show it exercised them all.
struct RuleCounts {
  int64_t vertex = 0, edge = 0, cascade = 0, moved = 0;
};

// Checks one step; returns the trajectory fingerprint contribution.
uint64_t check_step(RuleCounts& counts, const WarehouseSim& sim, const std::vector<int32_t>& before,
                    const std::vector<uint8_t>& done_before, const uint8_t* actions,
                    int64_t& collisions_seen, int64_t& illegal_seen) {
  const GridMap& m = sim.map();
  const int n = sim.num_robots();
  const int32_t* after = sim.positions();
  // Intended targets, computed here from the map alone.
  std::vector<int> target(n);
  int illegal = 0;
  for (int i = 0; i < n; ++i) {
    const int a = done_before[i] ? int{kWait} : int{actions[i]};
    const int u = m.next(before[i], a);
    target[i] = u < 0 ? before[i] : u;
    illegal += u < 0;
  }
  std::map<int, int> intended;
  std::map<int, int> at_start;
  for (int i = 0; i < n; ++i) {
    ++intended[target[i]];
    at_start[before[i]] = i;
  }
  int64_t vertex = 0, edge = 0;
  for (auto& [node, count] : intended) vertex += count - 1;
  for (int i = 0; i < n; ++i) {
    auto it = at_start.find(target[i]);
    if (target[i] != before[i] && it != at_start.end() && target[it->second] == before[i] &&
        i < it->second)
      ++edge;
  }
  EXPECT_EQ(sim.last_step_collisions(), vertex + edge);
  counts.vertex += vertex;
  counts.edge += edge;
  collisions_seen += vertex + edge;
  illegal_seen += illegal;

  std::set<int> occupied;
  uint64_t fingerprint = 0;
  for (int i = 0; i < n; ++i) {
    const int v = after[i];
    EXPECT_TRUE(v >= 0 && v < m.num_nodes());
    EXPECT_TRUE(m.is_free(m.x_of(v), m.y_of(v)));
    EXPECT_TRUE(occupied.insert(v).second) << "two robots on node " << v;
    EXPECT_EQ(sim.robot_at(v), i);
    // No jumps: stayed, or moved to the intended neighbour.
    EXPECT_TRUE(v == before[i] || v == target[i]) << "robot " << i << " jumped";
    if (done_before[i]) {
      EXPECT_EQ(v, before[i]) << "a done robot moved";
    }
    fingerprint = fingerprint * 1000003u + static_cast<uint64_t>(v);
  }
  for (int i = 0; i < n; ++i) {
    // No swaps.
    auto it = at_start.find(after[i]);
    if (after[i] != before[i] && it != at_start.end()) {
      EXPECT_NE(after[it->second], before[i])
          << "robots " << i << " and " << it->second << " swapped";
    }
    // A robot that wanted to move but stayed was blocked for a reason.
    if (target[i] != before[i] && after[i] == before[i]) {
      const bool contested = intended[target[i]] > 1;
      const auto holder = at_start.find(target[i]);
      const bool swap = holder != at_start.end() && target[holder->second] == before[i];
      const bool held = sim.robot_at(target[i]) >= 0;
      EXPECT_TRUE(contested || swap || held) << "robot " << i << " stayed for no reason";
      counts.cascade += !contested && !swap && held && intended[before[i]] == 0;
    }
    // A robot that moved had no conflict among the intentions.
    if (after[i] != before[i]) {
      ++counts.moved;
      EXPECT_EQ(intended[target[i]], 1);
    }
  }
  return fingerprint;
}

uint64_t rollout(const Variant& v, uint64_t seed, int episodes, RuleCounts& counts) {
  RandomTaskSource tasks(v.map, v.robots, seed);
  WarehouseSim sim(v.map, v.config, v.robots, seed);
  Rng rng(seed * 7 + 1);
  std::vector<uint8_t> actions(v.robots);
  Task task;
  uint64_t fingerprint = 0;
  for (int e = 0; e < episodes; ++e) {
    tasks.make(static_cast<uint64_t>(e), task);
    sim.reset(task, static_cast<uint64_t>(e));
    int64_t collisions = 0, illegal = 0;
    std::vector<int> arrival(v.robots, -1), moves(v.robots, 0);
    while (!sim.over()) {
      std::vector<int32_t> before(sim.positions(), sim.positions() + v.robots);
      std::vector<uint8_t> done_before(sim.done(), sim.done() + v.robots);
      provoking_actions(sim, rng, actions.data());
      sim.step(actions.data());
      fingerprint ^=
          check_step(counts, sim, before, done_before, actions.data(), collisions, illegal) +
          sim.t();
      for (int i = 0; i < v.robots; ++i) {
        if (sim.positions()[i] != before[i]) ++moves[i];
        if (!v.config.lifelong_goals && sim.done()[i] && arrival[i] < 0) arrival[i] = sim.t();
      }
      if (::testing::Test::HasFailure()) return fingerprint;
    }
    const EpisodeMetrics& m = sim.metrics();
    EXPECT_EQ(m.collisions(), collisions);
    EXPECT_EQ(m.illegal_actions, illegal);
    EXPECT_LE(m.steps, v.config.max_steps);
    if (!v.config.lifelong_goals) {
      int arrived = 0;
      int64_t soc = 0, path = 0;
      int makespan = 0;
      for (int i = 0; i < v.robots; ++i) {
        if (arrival[i] >= 0) {
          ++arrived;
          soc += arrival[i];
          path += moves[i];
          makespan = std::max(makespan, arrival[i]);
          EXPECT_EQ(sim.positions()[i], sim.goals()[i]);
        } else {
          soc += v.config.max_steps;
        }
      }
      EXPECT_EQ(m.arrived, arrived);
      EXPECT_EQ(m.sum_of_costs, soc);
      EXPECT_EQ(m.moves_of_arrived, path);
      EXPECT_EQ(m.makespan, arrived == v.robots ? makespan : v.config.max_steps);
    } else {
      EXPECT_EQ(m.steps, v.config.max_steps);
    }
    fingerprint = fingerprint * 31 + static_cast<uint64_t>(m.sum_of_costs + m.collisions());
  }
  return fingerprint;
}

class Conformance : public ::testing::TestWithParam<int> {};

TEST_P(Conformance, RandomRolloutsKeepEveryInvariantAndReplayExactly) {
  const Variant v = variants()[GetParam()];
  SCOPED_TRACE(v.name);
  RuleCounts counts;
  for (uint64_t seed : {1u, 2u}) {
    const uint64_t first = rollout(v, seed, 3, counts);
    ASSERT_FALSE(HasFailure());
    EXPECT_EQ(rollout(v, seed, 3, counts), first) << "replay differs";
  }
  EXPECT_GT(counts.moved, 0);
  if (v.robots >= 30) {  // crowded enough that every rule must have fired
    EXPECT_GT(counts.vertex, 0);
    EXPECT_GT(counts.edge, 0);
    EXPECT_GT(counts.cascade, 0);
  }
}

std::string variant_name(const ::testing::TestParamInfo<int>& p) {
  return variants()[p.param].name;
}

INSTANTIATE_TEST_SUITE_P(Maps, Conformance, ::testing::Range(0, 8), variant_name);

}  // namespace
}  // namespace gp
