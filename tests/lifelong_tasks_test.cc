// Lifelong goal sources (issue 21): goal cells (a cell-list file, shelf
// faces, map marks), per-robot sequences and a shared task queue with the
// first-come and nearest assigners, and the League of Robot Runners files.
// Every goal a robot is given is watched from outside the simulator, step by
// step; bad files fail at their line.

#include "warehouse/lifelong_tasks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "config/run_config.h"
#include "eval/evaluation.h"
#include "eval/pibt_controller.h"
#include "sim/warehouse_sim.h"
#include "test_maps.h"
#include "test_support.h"
#include "warehouse/bfs.h"

namespace gp {
namespace {

using test::contains;
using test::expect_input_error;

const std::string kRobotRunnersDir = std::string(GRAPHPROX_SOURCE_DIR) + "/data/robot-runners";

// Runs PIBT and records, per robot, every goal it was given in order (the
// first included) and checks each change happened on arrival.
struct GoalLog {
  std::vector<std::vector<int32_t>> goals;
  EpisodeMetrics metrics;
};

GoalLog run_pibt(const RunSetup& setup, uint64_t seed, int steps_limit = 0) {
  SimConfig sim = setup.sim;
  if (steps_limit) sim.max_steps = steps_limit;
  WarehouseSim s(setup.map, sim, setup.robots, seed);
  Task task;
  setup.make_tasks(seed)->make(0, task);
  s.reset(task, 0);
  PibtController pibt;
  pibt.begin_episode(s, seed);
  GoalLog log;
  const int n = s.num_robots();
  log.goals.resize(n);
  for (int i = 0; i < n; ++i) log.goals[i].push_back(s.goals()[i]);
  std::vector<uint8_t> actions(n);
  while (!s.over()) {
    pibt.act(s, actions.data());
    s.step(actions.data());
    for (int i = 0; i < n; ++i) {
      if (s.goals()[i] == log.goals[i].back()) continue;
      EXPECT_EQ(s.positions()[i], log.goals[i].back()) << "robot " << i << " step " << s.t();
      log.goals[i].push_back(s.goals()[i]);
    }
  }
  log.metrics = s.metrics();
  return log;
}

class LifelongTasksTest : public test::TempDirTest {
 protected:
  RunSetup setup(const std::string& body) {
    return parse_run_config(body, write("run.textproto", body));
  }
};

constexpr const char* kWarehouse = "map { warehouse { width: 20 height: 20 } }\n";

TEST_F(LifelongTasksTest, GoalCellFileGoalsStayInTheSet) {
  write("cells.txt", "# pick faces\n0 0\n19 19\n\n0 19\n19 0\n");
  const RunSetup s = setup(std::string(kWarehouse) + R"(
    robots: 3
    sim { max_steps: 200 lifelong_goals: true lifelong { goal_cells { file: "cells.txt" } } }
  )");
  const std::set<int32_t> cells = {s.map->node_at(0, 0), s.map->node_at(19, 19),
                                   s.map->node_at(0, 19), s.map->node_at(19, 0)};
  const GoalLog log = run_pibt(s, 5);
  int64_t given = 0;
  for (const auto& g : log.goals) {
    for (const int32_t v : g) EXPECT_TRUE(cells.count(v)) << "goal " << v << " is not listed";
    given += static_cast<int64_t>(g.size()) - 1;
  }
  EXPECT_GT(log.metrics.goals_reached, 6);  // corners are 38 steps apart at most
  EXPECT_EQ(log.metrics.goals_reached, given);
  EXPECT_EQ(log.metrics.tasks_finished, log.metrics.goals_reached);
}

TEST_F(LifelongTasksTest, ShelfFaceGoalsAreBesideAnObstacleAndSeeded) {
  const RunSetup s = setup(std::string(kWarehouse) + R"(
    robots: 10
    sim { max_steps: 120 lifelong_goals: true lifelong { goal_cells { shelf_faces: true } } }
  )");
  const GoalLog a = run_pibt(s, 9), b = run_pibt(s, 9), c = run_pibt(s, 10);
  for (const auto& g : a.goals)
    for (const int32_t v : g) EXPECT_EQ(s.map->node_type(v), NodeType::kPick);
  EXPECT_EQ(a.goals, b.goals);  // the same seed, the same goals
  EXPECT_NE(a.goals, c.goals);
  EXPECT_GT(a.metrics.goals_reached, 10);
}

TEST_F(LifelongTasksTest, MarkedCellsOfAMapFile) {
  write("marked.map", "type octile\nheight 3\nwidth 5\nmap\nE...S\n.@@@.\nE...E\n");
  const RunSetup s = setup(R"(
    map { file: "marked.map" }
    robots: 2
    sim { max_steps: 60 lifelong_goals: true lifelong { goal_cells { marks: "E" } } }
  )");
  const std::set<int32_t> e = {s.map->node_at(0, 0), s.map->node_at(0, 2), s.map->node_at(4, 2)};
  const GoalLog log = run_pibt(s, 2);
  for (const auto& g : log.goals)
    for (const int32_t v : g) EXPECT_TRUE(e.count(v));
  EXPECT_GT(log.metrics.goals_reached, 2);
}

TEST_F(LifelongTasksTest, PerRobotSequencesAreVisitedInOrderThenTheRobotIdles) {
  write("tasks.txt", "per_robot\n# robot 0, then robot 1\n5,0 19,5 0,5\n19,19\n");
  const RunSetup s = setup(std::string(kWarehouse) + R"(
    robots: 2
    sim { max_steps: 200 lifelong_goals: true lifelong { task_file: "tasks.txt" } }
  )");
  const GoalLog log = run_pibt(s, 1);
  const auto at = [&](int x, int y) { return s.map->node_at(x, y); };
  // After its last goal a robot's goal is the cell it idles on: its last goal.
  EXPECT_EQ(log.goals[0], (std::vector<int32_t>{at(5, 0), at(19, 5), at(0, 5)}));
  EXPECT_EQ(log.goals[1], (std::vector<int32_t>{at(19, 19)}));
  EXPECT_EQ(log.metrics.goals_reached, 4);
  EXPECT_EQ(log.metrics.service_times.size(), 4u);
}

TEST_F(LifelongTasksTest, QueueFirstComeTakesTasksInFileOrderAndCountsEachTaskOnce) {
  // Three two-errand tasks for one robot, revealed all at once.
  write("tasks.txt", "queue\n2,0 2,1\n4,0 4,1\n0,0 0,1\n");
  const RunSetup s = setup(std::string(kWarehouse) + R"(
    robots: 1
    sim { max_steps: 200 lifelong_goals: true lifelong { task_file: "tasks.txt" } }
  )");
  const GoalLog log = run_pibt(s, 1);
  const auto at = [&](int x, int y) { return s.map->node_at(x, y); };
  EXPECT_EQ(log.goals[0],
            (std::vector<int32_t>{at(2, 0), at(2, 1), at(4, 0), at(4, 1), at(0, 0), at(0, 1)}));
  EXPECT_EQ(log.metrics.goals_reached, 6);
  EXPECT_EQ(log.metrics.tasks_finished, 3);
}

TEST_F(LifelongTasksTest, QueueNearestTakesTheClosestRevealedTask) {
  write("tasks.txt", "queue\n19,19 19,18\n19,0 18,0\n1,0 1,1\n");
  const RunSetup s = setup(std::string(kWarehouse) + R"(
    robots: 1
    tasks { random {} }
    sim { max_steps: 300 lifelong_goals: true lifelong { task_file: "tasks.txt" assigner: "nearest" } }
  )");
  // Whatever the start, the first task is the revealed one whose first
  // errand is nearest; each later one is the nearest from where the last ended.
  const GoalLog log = run_pibt(s, 4);
  const auto& g = log.goals[0];
  ASSERT_EQ(g.size(), 6u);
  std::vector<int32_t> d(static_cast<size_t>(s.map->num_nodes())), q;
  Task t;
  s.make_tasks(4)->make(0, t);
  const std::vector<std::pair<int32_t, int32_t>> firsts = {
      {s.map->node_at(19, 19), s.map->node_at(19, 18)},
      {s.map->node_at(19, 0), s.map->node_at(18, 0)},
      {s.map->node_at(1, 0), s.map->node_at(1, 1)}};
  std::vector<std::pair<int32_t, int32_t>> left = firsts;
  int32_t from = t.starts[0];
  for (size_t k = 0; k < 3; ++k) {
    bfs_distances_into(*s.map, from, d.data(), q);
    const auto best = std::min_element(left.begin(), left.end(),
                                       [&](auto a, auto b) { return d[a.first] < d[b.first]; });
    EXPECT_EQ(g[2 * k], best->first) << "task " << k;
    EXPECT_EQ(g[2 * k + 1], best->second);
    from = best->second;
    left.erase(best);
  }
  EXPECT_EQ(log.metrics.tasks_finished, 3);
}

TEST_F(LifelongTasksTest, BadGoalCellAndTaskFilesFailAtTheirLine) {
  const auto map = test::map_from_rows({"....", ".@..", "...."});
  const auto fails = [&](const std::string& text, bool tasks, int line, const std::string& what) {
    const std::string p = write("bad.txt", text);
    const InputError e = expect_input_error([&] {
      if (tasks) {
        read_task_file(*map, p);
      } else {
        read_goal_cell_file(*map, p);
      }
    });
    EXPECT_EQ(e.file(), p) << text;
    EXPECT_EQ(e.line(), line) << text << ": " << e.what();
    EXPECT_TRUE(contains(e.what(), what)) << e.what();
  };
  fails("0 0\n1 1\n", false, 2, "obstacle");
  fails("0 0\n9 0\n", false, 2, "off the");
  fails("0 0\n2 2\n0 0\n", false, 3, "listed twice (first on line 1)");
  fails("# one\n0 0 0\n", false, 2, "expected 'x y'");
  fails("0 0\n", false, 0, "at least 2 goal cells");
  fails("tasks\n0,0\n", true, 1, "'queue' or 'per_robot'");
  fails("queue\n0,0 1;1\n", true, 2, "expected a cell as x,y, got '1;1'");
  fails("queue\n0,0 1,1\n", true, 2, "obstacle");
  fails("# nothing\n", true, 1, "empty");
  fails("per_robot\n", true, 1, "lists no tasks");
}

TEST_F(LifelongTasksTest, ConfigRefusesSourcesThatDoNotFit) {
  write("cells.txt", "0 0\n1 0\n");
  write("queue.txt", "queue\n0,0\n1,0\n");
  write("robots.txt", "per_robot\n0,0\n");
  const auto fails = [&](const std::string& body, const std::string& what) {
    const InputError e = expect_input_error([&] { setup(body); });
    EXPECT_TRUE(contains(e.what(), what)) << e.what();
    EXPECT_GT(e.line(), 0) << e.what();
  };
  const std::string wh(kWarehouse);
  fails(wh + "robots: 2\nsim {\n lifelong { free_cells: true } }",
        "needs sim.lifelong_goals: true");
  fails(wh + "robots: 2\nsim { lifelong_goals: true\n lifelong { goal_cells { marks: \"E\" } } }",
        "needs a map file");
  fails(wh + "robots: 2\nsim { lifelong_goals: true lifelong { goal_cells { file: \"cells.txt\" }\n"
             " assigner: \"nearest\" } }",
        "task queues only");
  fails(wh + "robots: 2\nsim { lifelong_goals: true lifelong { task_file: \"queue.txt\"\n"
             " assigner: \"closest\" } }",
        "\"first_come\" or \"nearest\"");
  fails(
      wh +
          "robots: 3\nsim { lifelong_goals: true lifelong { task_file: \"queue.txt\" reveal: 2 } }",
      "reveal at least one task per robot");
  fails(wh + "robots: 2\nsim { lifelong_goals: true lifelong { task_file: \"robots.txt\" } }",
        "has 1 goal sequences");
}

TEST(RobotRunners, TheMazeExampleReadsAsItsFilesSay) {
  const RobotRunnersProblem p =
      read_robot_runners_problem(kRobotRunnersDir + "/maze.domain/maze-example_40.json");
  EXPECT_EQ(p.team_size, 40);
  EXPECT_DOUBLE_EQ(p.tasks_reveal, 1.5);
  ASSERT_EQ(p.starts.size(), 40u);
  ASSERT_EQ(p.tasks.size(), 160u);
  // The first task line of the file: "203,453".
  EXPECT_EQ(p.tasks.front(), (std::vector<int32_t>{203, 453}));
  EXPECT_EQ(p.task_lines.front(), 3);  // after the comment and the count
  const GridMap map = read_movingai_map(p.map_path);
  EXPECT_EQ(map.num_nodes(), 666);
  const std::vector<int32_t> starts = robot_runners_starts(p, map, 40);
  EXPECT_EQ(std::set<int32_t>(starts.begin(), starts.end()).size(), 40u);
  const LifelongTasks q = robot_runners_queue(p, map, 40, TaskAssigner::kNearest);
  EXPECT_EQ(q.open, 60);  // 1.5 x 40
  EXPECT_EQ(map.x_of(q.sequences[0][0]), 203 % 32);
  EXPECT_EQ(map.y_of(q.sequences[0][0]), 203 / 32);
}

TEST(RobotRunners, TheMazeExampleRunsEndToEndWithBothAssigners) {
  const std::string config =
      std::string(GRAPHPROX_SOURCE_DIR) + "/configs/lifelong/robot-runners-maze40.textproto";
  RunSetup s = load_run_config(config);
  ASSERT_TRUE(s.robot_runners);
  EXPECT_EQ(s.robots, 40);
  EvalOptions options;
  options.episodes = 1;
  options.seed = 1;
  PibtController pibt;
  const MethodSummary nearest = evaluate(s, pibt, options);
  EXPECT_GT(nearest.tasks_per_step.mean, 0.1);  // 40 robots over 500 steps
  EXPECT_NEAR(nearest.throughput.mean, 2 * nearest.tasks_per_step.mean, 0.05);
  auto first_come = std::make_shared<LifelongTasks>(*s.sim.lifelong_tasks);
  first_come->assigner = TaskAssigner::kFirstCome;
  s.sim.lifelong_tasks = first_come;
  const MethodSummary fcfs = evaluate(s, pibt, options);
  EXPECT_GT(fcfs.tasks_per_step.mean, 0.0);
  // Taking the nearest task shortens the trips to first errands.
  EXPECT_LT(nearest.service_mean.mean, fcfs.service_mean.mean);
}

TEST_F(LifelongTasksTest, BadRobotRunnersFilesFailAtTheirLine) {
  const std::string map = "type octile\nheight 2\nwidth 3\nmap\n...\n.@.\n";
  const auto problem = [&](const std::string& agents, const std::string& tasks, int team) {
    write("p/m.map", map);
    write("p/a.agents", agents);
    write("p/t.tasks", tasks);
    return write("p/x.json",
                 "{\"mapFile\": \"m.map\", \"agentFile\": \"a.agents\", "
                 "\"taskFile\": \"t.tasks\", \"teamSize\": " +
                     std::to_string(team) + ", \"numTasksReveal\": 1.0}");
  };
  const auto fails = [&](const std::string& agents, const std::string& tasks, int team,
                         const std::string& file, int line, const std::string& what) {
    const std::string json = problem(agents, tasks, team);
    const InputError e = expect_input_error([&] {
      const RobotRunnersProblem p = read_robot_runners_problem(json);
      const GridMap m = read_movingai_map(p.map_path);
      robot_runners_starts(p, m, team);
      robot_runners_queue(p, m, team, TaskAssigner::kFirstCome);
    });
    EXPECT_EQ(e.file(), path("p/" + file)) << e.what();
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_TRUE(contains(e.what(), what)) << e.what();
  };
  fails("2\n0\n2\n", "1\n5,6\n", 2, "t.tasks", 2, "location 6 is off");
  fails("2\n0\n4\n", "1\n5\n", 2, "a.agents", 3, "obstacle");
  fails("2\n0\n0\n", "1\n5\n", 2, "a.agents", 3, "starts where agent 0 does");
  fails("# v\n3\n0\n1\n", "1\n5\n", 2, "a.agents", 4, "says 3 agents, found 2");
  fails("1\n0\n", "1\n5\n", 2, "a.agents", 0, "teamSize 2");
  fails("1\n0\n", "1\nfive\n", 1, "t.tasks", 2, "got 'five'");
}

TEST(TaskAssignerNames, ParseIsTheInverseOfToStringAndRefusesOthers) {
  for (TaskAssigner a : {TaskAssigner::kFirstCome, TaskAssigner::kNearest})
    EXPECT_EQ(parse_task_assigner(to_string(a)), a);
  EXPECT_FALSE(parse_task_assigner("Nearest").has_value());
  EXPECT_FALSE(parse_task_assigner("").has_value());
}

}  // namespace
}  // namespace gp
