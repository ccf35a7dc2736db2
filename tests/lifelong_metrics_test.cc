// Lifelong metrics (issue 21): the simulator's goal count and per-goal
// service times match arrivals counted from outside, step by step; eval's
// summary turns them into throughput, service mean and 95th percentile and
// collisions per robot-step, and its table and JSON carry them.

#include <gtest/gtest.h>

#include <algorithm>

#include "config/run_config.h"
#include "eval/evaluation.h"
#include "eval/pibt_controller.h"
#include "eval/random_controller.h"
#include "sim/warehouse_sim.h"

namespace gp {
namespace {

RunSetup lifelong_setup() {
  return parse_run_config(R"(
    map { warehouse { width: 20 height: 20 } }
    robots: 12
    sim { max_steps: 150 lifelong_goals: true }
  )",
                          "inline.textproto");
}

TEST(LifelongMetrics, GoalsAndServiceTimesMatchArrivalsCountedFromOutside) {
  const RunSetup setup = lifelong_setup();
  auto tasks = setup.make_tasks(3);
  Task task;
  tasks->make(0, task);
  WarehouseSim sim(setup.map, setup.sim, setup.robots, 3);
  sim.reset(task, 0);
  PibtController pibt;
  pibt.begin_episode(sim, 3);
  const int n = sim.num_robots();
  // A robot's goal changes exactly when it reached the one it had.
  std::vector<int32_t> goal(task.goals), assigned(n, 0), counted;
  const auto count = [&] {
    for (int i = 0; i < n; ++i) {
      if (sim.goals()[i] == goal[i]) continue;
      EXPECT_EQ(sim.positions()[i], goal[i]) << "robot " << i << " step " << sim.t();
      counted.push_back(sim.t() - assigned[i]);
      assigned[i] = sim.t();
      goal[i] = sim.goals()[i];
    }
  };
  count();
  std::vector<uint8_t> actions(n);
  while (!sim.over()) {
    pibt.act(sim, actions.data());
    sim.step(actions.data());
    count();
  }
  const EpisodeMetrics& m = sim.metrics();
  ASSERT_GT(counted.size(), 20u);  // 12 robots, 150 steps on a 20x20 floor
  EXPECT_EQ(m.goals_reached, static_cast<int64_t>(counted.size()));
  std::vector<int32_t> service = m.service_times;
  std::sort(service.begin(), service.end());
  std::sort(counted.begin(), counted.end());
  EXPECT_EQ(service, counted);
  EXPECT_EQ(m.steps, 150);
  EXPECT_DOUBLE_EQ(m.throughput(), static_cast<double>(counted.size()) / 150.0);
}

TEST(LifelongMetrics, SummaryTableAndJsonCarryThroughputAndServiceTimes) {
  EpisodeResult a;
  a.lifelong = true;
  a.metrics.robots = 2;
  a.metrics.steps = 10;
  a.metrics.goals_reached = 4;
  a.metrics.service_times = {3, 1, 10, 2};
  a.metrics.vertex_collisions = 2;
  EpisodeResult b = a;
  b.metrics.goals_reached = 2;
  b.metrics.service_times = {4, 6};
  b.metrics.vertex_collisions = 0;
  const MethodSummary s = summarise("pibt", {a, b});
  ASSERT_TRUE(s.lifelong);
  EXPECT_DOUBLE_EQ(s.throughput.mean, (0.4 + 0.2) / 2);
  EXPECT_DOUBLE_EQ(s.service_mean.mean, (4.0 + 5.0) / 2);
  EXPECT_DOUBLE_EQ(s.service_p95.mean, (10.0 + 6.0) / 2);  // nearest rank
  EXPECT_DOUBLE_EQ(s.collisions_per_robot_step.mean, (0.1 + 0.0) / 2);
  EXPECT_EQ(lifelong_summary(a.metrics),
            "4 goals reached, 0.400 goals/step, service mean 4.0 steps (p95 10)");
  const std::string table = format_table({s});
  for (const char* col : {"goals / step", "service mean", "service p95", "collisions / robot-step"})
    EXPECT_NE(table.find(col), std::string::npos) << col;
  EXPECT_EQ(table.find("all-success"), std::string::npos);

  const RunSetup setup = lifelong_setup();
  RandomController random;
  EvalOptions opt;
  opt.episodes = 2;
  const MethodSummary measured = evaluate(setup, random, opt);
  const std::string json = eval_json(setup, opt, {measured});
  for (const char* key : {"\"throughput\"", "\"service_time_mean\"", "\"service_time_p95\"",
                          "\"collisions_per_robot_step\"", "\"lifelong_goals\": true"})
    EXPECT_NE(json.find(key), std::string::npos) << key;
}

TEST(LifelongMetrics, ClassicRunsKeepTheirColumnsAndNoLifelongKeys) {
  const RunSetup setup = parse_run_config(R"(
    map { warehouse { width: 20 height: 20 } }
    robots: 4
    sim { max_steps: 40 }
  )",
                                          "inline.textproto");
  RandomController random;
  EvalOptions opt;
  opt.episodes = 1;
  const MethodSummary s = evaluate(setup, random, opt);
  EXPECT_FALSE(s.lifelong);
  EXPECT_NE(format_table({s}).find("all-success"), std::string::npos);
  EXPECT_EQ(eval_json(setup, opt, {s}).find("\"throughput\""), std::string::npos);
}

}  // namespace
}  // namespace gp
