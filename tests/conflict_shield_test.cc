// ConflictShield: the moves that would collide become waits (the farther
// robot keeps its move), moves that would not are left alone, and random
// joint actions through the shield never produce a collision.

#include "eval/conflict_shield.h"

#include <gtest/gtest.h>

#include "sim/random_walk.h"
#include "test_maps.h"
#include "warehouse/tasks.h"
#include "warehouse/warehouse_generator.h"

namespace gp {
namespace {

struct Robot {
  int sx, sy, gx, gy;
};

class ShieldTest : public ::testing::Test {
 protected:
  void start(const std::vector<std::string>& rows, const std::vector<Robot>& robots) {
    map_ = test::map_from_rows(rows);
    Task task;
    for (const Robot& r : robots) {
      task.starts.push_back(map_->node_at(r.sx, r.sy));
      task.goals.push_back(map_->node_at(r.gx, r.gy));
    }
    sim_ = std::make_unique<WarehouseSim>(map_, SimConfig{}, static_cast<int>(robots.size()), 1);
    sim_->reset(task);
  }
  // Shields `actions`, steps, and returns the shielded actions.
  std::vector<uint8_t> step(std::vector<uint8_t> actions, int* changed = nullptr) {
    const int c = shield_.apply(*sim_, actions.data());
    if (changed) *changed = c;
    sim_->step(actions.data());
    return actions;
  }
  std::shared_ptr<const GridMap> map_;
  std::unique_ptr<WarehouseSim> sim_;
  ConflictShield shield_;
};

using A = std::vector<uint8_t>;

TEST_F(ShieldTest, TheFartherRobotKeepsAContestedCell) {
  // Both want (1,0); robot 1's goal is farther.
  start({"...", "..."}, {{0, 0, 2, 0}, {2, 0, 0, 1}});
  int changed = 0;
  EXPECT_EQ(step({kEast, kWest}, &changed), (A{kWait, kWest}));
  EXPECT_EQ(changed, 1);
  EXPECT_EQ(sim_->metrics().collisions(), 0);
}

TEST_F(ShieldTest, ASwapBecomesTwoWaitsWithoutACollision) {
  start({"....."}, {{1, 0, 4, 0}, {2, 0, 0, 0}});
  EXPECT_EQ(step({kEast, kWest}), (A{kWait, kWait}));
  EXPECT_EQ(sim_->metrics().collisions(), 0);
}

TEST_F(ShieldTest, AMoverIntoAWaitingRobotWaits) {
  start({"...."}, {{0, 0, 3, 0}, {1, 0, 2, 0}});
  EXPECT_EQ(step({kEast, kWait}), (A{kWait, kWait}));
  EXPECT_EQ(sim_->metrics().collisions(), 0);
}

TEST_F(ShieldTest, ChainsAndRotationsAreLeftAlone) {
  start({"....."}, {{0, 0, 4, 0}, {1, 0, 3, 0}});
  int changed = -1;
  EXPECT_EQ(step({kEast, kEast}, &changed), (A{kEast, kEast}));
  EXPECT_EQ(changed, 0);
  start({"..", ".."}, {{0, 0, 1, 1}, {1, 0, 0, 1}, {1, 1, 0, 0}, {0, 1, 1, 0}});
  EXPECT_EQ(step({kEast, kSouth, kWest, kNorth}, &changed), (A{kEast, kSouth, kWest, kNorth}));
  EXPECT_EQ(changed, 0);
}

TEST_F(ShieldTest, RandomJointActionsThroughTheShieldNeverCollide) {
  WarehouseSpec spec;
  spec.width = 24;
  spec.height = 16;
  auto map = std::make_shared<const GridMap>(generate_warehouse(spec));
  RandomTaskSource tasks(map, 40, 3);
  SimConfig config;
  config.max_steps = 200;
  WarehouseSim sim(map, config, 40, 3);
  Rng rng(9);
  std::vector<uint8_t> actions(40);
  int64_t changed = 0;
  Task task;
  for (uint64_t e = 0; e < 5; ++e) {
    tasks.make(e, task);
    sim.reset(task, e);
    while (!sim.over()) {
      random_walk_actions(sim, rng, actions.data());
      changed += shield_.apply(sim, actions.data());
      sim.step(actions.data());
      ASSERT_EQ(sim.last_step_collisions(), 0) << "episode " << e << " step " << sim.t();
    }
  }
  EXPECT_GT(changed, 0);  // the random walk does try to collide
}

}  // namespace
}  // namespace gp
