// The independent plan validator: hand-made good plans pass, and each kind of
// violation is caught with the right robot, time and cell.

#include "planners/plan_validator.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_maps.h"

namespace gp {
namespace {

using ::testing::HasSubstr;

struct XY {
  int x, y;
};

class PlanValidator : public ::testing::Test {
 protected:
  // Robots are given as paths of cells; starts are the first cells and goals
  // the last ones unless set otherwise.
  void make(const std::vector<std::string>& rows, const std::vector<std::vector<XY>>& paths) {
    map_ = test::map_from_rows(rows);
    task_ = Task{};
    plan_ = Plan{};
    for (const auto& p : paths) {
      plan_.paths.emplace_back();
      for (const XY& c : p) plan_.paths.back().push_back(map_->node_at(c.x, c.y));
      task_.starts.push_back(plan_.paths.back().front());
      task_.goals.push_back(plan_.paths.back().back());
    }
  }
  void set_goal(int robot, XY c) { task_.goals[robot] = map_->node_at(c.x, c.y); }
  PlanCheck check(bool require_goals = true) const {
    return validate_plan(*map_, task_, plan_, require_goals);
  }
  std::shared_ptr<const GridMap> map_;
  Task task_;
  Plan plan_;
};

TEST_F(PlanValidator, AcceptsIndependentPathsWaitsAndFollowing) {
  make({".....", "....."}, {{{0, 0}, {1, 0}, {2, 0}, {3, 0}},  // leads
                            {{0, 1}, {0, 0}, {1, 0}, {2, 0}},  // follows into vacated cells
                            {{4, 1}, {4, 1}, {3, 1}}});        // waits, then moves
  const PlanCheck c = check();
  EXPECT_TRUE(c.ok) << c.error;
  EXPECT_TRUE(c.error.empty());
}

TEST_F(PlanValidator, AcceptsARotationOfFourRobots) {
  make({"..", ".."}, {{{0, 0}, {1, 0}}, {{1, 0}, {1, 1}}, {{1, 1}, {0, 1}}, {{0, 1}, {0, 0}}});
  const PlanCheck c = check();
  EXPECT_TRUE(c.ok) << c.error;
}

TEST_F(PlanValidator, AcceptsARobotThatStartsOnItsGoal) {
  make({"...."}, {{{0, 0}}, {{1, 0}, {2, 0}, {3, 0}}});
  const PlanCheck c = check();
  EXPECT_TRUE(c.ok) << c.error;
}

TEST_F(PlanValidator, RejectsTheWrongNumberOfPaths) {
  make({"...."}, {{{0, 0}}, {{1, 0}}});
  plan_.paths.pop_back();
  const PlanCheck c = check();
  EXPECT_FALSE(c.ok);
  EXPECT_THAT(c.error, HasSubstr("1 paths, task 2"));
}

TEST_F(PlanValidator, RejectsAnEmptyPath) {
  make({"...."}, {{{0, 0}}, {{1, 0}}});
  plan_.paths[1].clear();
  const PlanCheck c = check(false);
  EXPECT_FALSE(c.ok);
  EXPECT_THAT(c.error, HasSubstr("robot 1: empty path"));
}

TEST_F(PlanValidator, RejectsANodeOffTheMap) {
  make({".@..", "...."}, {{{0, 0}, {0, 1}}, {{3, 1}, {3, 0}}});
  plan_.paths[1].push_back(map_->num_nodes());
  PlanCheck c = check(false);
  EXPECT_FALSE(c.ok);
  EXPECT_THAT(c.error, HasSubstr("robot 1 at t=2"));
  EXPECT_THAT(c.error, HasSubstr("off the map"));
  plan_.paths[1].back() = -1;
  c = check(false);
  EXPECT_FALSE(c.ok);
  EXPECT_THAT(c.error, HasSubstr("robot 1 at t=2"));
}

TEST_F(PlanValidator, RejectsAPathThatDoesNotBeginOnTheStart) {
  make({"....."}, {{{0, 0}, {1, 0}}, {{3, 0}, {2, 0}}});
  task_.starts[1] = map_->node_at(4, 0);
  const PlanCheck c = check(false);
  EXPECT_FALSE(c.ok);
  EXPECT_THAT(c.error, HasSubstr("robot 1 at t=0: path starts on (3,0), its start is (4,0)"));
}

TEST_F(PlanValidator, RejectsJumpsDiagonalAndAcrossAWall) {
  make({"...", "...", "..."}, {{{0, 0}, {1, 1}}});  // diagonal
  PlanCheck c = check(false);
  EXPECT_FALSE(c.ok);
  EXPECT_THAT(c.error, HasSubstr("robot 0 at t=0->1: jumps from (0,0) to (1,1)"));

  make({".@."}, {{{0, 0}, {0, 0}, {2, 0}}});  // over an obstacle
  c = check(false);
  EXPECT_FALSE(c.ok);
  EXPECT_THAT(c.error, HasSubstr("robot 0 at t=1->2: jumps from (0,0) to (2,0)"));

  make({"....", "...."}, {{{0, 1}}, {{0, 0}, {1, 0}, {3, 0}}});  // two cells in a row
  c = check(false);
  EXPECT_FALSE(c.ok);
  EXPECT_THAT(c.error, HasSubstr("robot 1 at t=1->2: jumps from (1,0) to (3,0)"));
}

TEST_F(PlanValidator, RejectsAVertexConflictNamingRobotsTimeAndCell) {
  make({".....", "..@.."}, {{{0, 0}, {1, 0}, {2, 0}}, {{4, 0}, {3, 0}, {2, 0}}});
  const PlanCheck c = check();
  EXPECT_FALSE(c.ok);
  EXPECT_THAT(c.error, HasSubstr("robots 0 and 1 are both on (2,0) at t=2"));
}

TEST_F(PlanValidator, RejectsSharedStarts) {
  make({"...."}, {{{1, 0}, {0, 0}}, {{1, 0}, {2, 0}}});
  const PlanCheck c = check();
  EXPECT_FALSE(c.ok);
  EXPECT_THAT(c.error, HasSubstr("robots 0 and 1 are both on (1,0) at t=0"));
}

TEST_F(PlanValidator, RejectsASwapAlongAnEdge) {
  make({"....", "...."}, {{{0, 1}}, {{1, 0}, {1, 0}, {2, 0}}, {{2, 0}, {2, 0}, {1, 0}}});
  const PlanCheck c = check();
  EXPECT_FALSE(c.ok);
  EXPECT_THAT(c.error, HasSubstr("robots 1 and 2 swap (1,0) <-> (2,0) at t=1->2"));
}

TEST_F(PlanValidator, ARobotStaysOnItsLastCellAndCollidesWithALaterArrival) {
  // Robot 0 finishes at t=1 on (1,0); robot 1 reaches that cell at t=3.
  make({"....", "...."}, {{{0, 0}, {1, 0}}, {{3, 1}, {2, 1}, {1, 1}, {1, 0}, {0, 0}}});
  set_goal(0, {1, 0});
  const PlanCheck c = check(false);
  EXPECT_FALSE(c.ok);
  EXPECT_THAT(c.error, HasSubstr("robots 0 and 1 are both on (1,0) at t=3"));
  EXPECT_THAT(c.error, HasSubstr("robot 0's path ended at t=1"));
}

TEST_F(PlanValidator, MovingOntoAStandingRobotIsAVertexConflict) {
  // Robot 0's path is one cell long; it stays on (1,0) for good.
  make({"...."}, {{{1, 0}}, {{2, 0}, {1, 0}}});
  const PlanCheck c = check(false);
  EXPECT_FALSE(c.ok);
  EXPECT_THAT(c.error, HasSubstr("robots 0 and 1 are both on (1,0) at t=1"));
}

TEST_F(PlanValidator, WithGoalsRequiredAPathMustEndOnItsGoal) {
  make({"....", "...."}, {{{0, 0}, {1, 0}}, {{3, 1}, {2, 1}}});
  set_goal(1, {0, 1});
  PlanCheck c = check();
  EXPECT_FALSE(c.ok);
  EXPECT_THAT(c.error, HasSubstr("robot 1: path ends on (2,1) at t=1, its goal is (0,1)"));
  c = check(/*require_goals=*/false);
  EXPECT_TRUE(c.ok) << c.error;
}

TEST_F(PlanValidator, WithGoalsRequiredAPathMayNotPassItsGoalEarly) {
  // Robot 0 crosses its goal (1,0) at t=1 and comes back at t=3: in the
  // simulator it would be done at t=1.
  make({"...", "..."}, {{{0, 0}, {1, 0}, {2, 0}, {1, 0}}});
  PlanCheck c = check();
  EXPECT_FALSE(c.ok);
  EXPECT_THAT(c.error,
              HasSubstr("robot 0 at t=1: reaches its goal (1,0) before its final step t=3"));
  c = check(/*require_goals=*/false);
  EXPECT_TRUE(c.ok) << c.error;
}

TEST_F(PlanValidator, WithGoalsRequiredARobotStartingOnItsGoalMayNotLeave) {
  make({"..."}, {{{1, 0}, {2, 0}, {1, 0}}});
  const PlanCheck c = check();
  EXPECT_FALSE(c.ok);
  EXPECT_THAT(c.error, HasSubstr("robot 0 at t=0: reaches its goal (1,0)"));
}

TEST_F(PlanValidator, CrossingAnotherRobotsGoalIsFine) {
  // Robot 1 passes over robot 0's goal (2,0) before robot 0 arrives there.
  make({"....", "...."}, {{{0, 1}, {1, 1}, {2, 1}, {2, 0}}, {{3, 0}, {2, 0}, {1, 0}, {0, 0}}});
  const PlanCheck c = check();
  EXPECT_TRUE(c.ok) << c.error;
}

TEST_F(PlanValidator, ReportsTheFirstProblemInTime) {
  // Vertex conflicts at t=1 and t=2: the first one is reported.
  make({"......"}, {{{0, 0}, {1, 0}, {2, 0}, {3, 0}}, {{2, 0}, {1, 0}, {2, 0}, {3, 0}}});
  const PlanCheck c = check(false);
  EXPECT_FALSE(c.ok);
  EXPECT_THAT(c.error, HasSubstr("robots 0 and 1 are both on (1,0) at t=1"));
}

}  // namespace
}  // namespace gp
