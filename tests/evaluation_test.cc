#include "eval/evaluation.h"

#include <gtest/gtest.h>

#include "config/run_config.h"
#include "eval/random_controller.h"
#include "util/input_error.h"

namespace gp {
namespace {

RunSetup small_setup() {
  return parse_run_config(R"(
    map { warehouse { width: 20 height: 20 } }
    robots: 8
    sim { max_steps: 60 }
  )",
                          "inline.textproto");
}

// Replays fixed actions; records which tasks it saw.
class RecordingController final : public Controller {
 public:
  std::string name() const override { return "recording"; }
  void begin_episode(const WarehouseSim& sim, uint64_t) override {
    starts.emplace_back(sim.positions(), sim.positions() + sim.num_robots());
  }
  void act(const WarehouseSim& sim, uint8_t* actions) override {
    std::fill(actions, actions + sim.num_robots(), kWait);
  }
  std::vector<std::vector<int32_t>> starts;
};

TEST(Evaluation, EveryMethodSeesTheSameSeededTasks) {
  const RunSetup setup = small_setup();
  RecordingController a, b;
  EvalOptions opt;
  opt.episodes = 4;
  opt.seed = 7;
  evaluate(setup, a, opt);
  evaluate(setup, b, opt);
  EXPECT_EQ(a.starts, b.starts);
  RecordingController c;
  opt.seed = 8;
  evaluate(setup, c, opt);
  EXPECT_NE(a.starts, c.starts);
}

TEST(Evaluation, WaitingForeverFailsEveryRobotAtTheTimeLimit) {
  const RunSetup setup = small_setup();
  RecordingController waiter;
  EvalOptions opt;
  opt.episodes = 3;
  const MethodSummary s = evaluate(setup, waiter, opt);
  EXPECT_EQ(s.episodes, 3);
  EXPECT_DOUBLE_EQ(s.success_rate.mean, 0.0);
  EXPECT_DOUBLE_EQ(s.makespan.mean, 60.0);
  EXPECT_DOUBLE_EQ(s.sum_of_costs.mean, 8 * 60.0);
  EXPECT_DOUBLE_EQ(s.collisions.mean, 0.0);
  EXPECT_TRUE(std::isnan(s.avg_path_length.mean));
}

TEST(Evaluation, RandomWalkIsReproducibleAndSummariesMatchEpisodes) {
  const RunSetup setup = small_setup();
  RandomController r1, r2;
  EvalOptions opt;
  opt.episodes = 5;
  const MethodSummary a = evaluate(setup, r1, opt), b = evaluate(setup, r2, opt);
  double success = 0;
  for (int e = 0; e < 5; ++e) {
    EXPECT_EQ(a.per_episode[e].metrics.sum_of_costs, b.per_episode[e].metrics.sum_of_costs);
    EXPECT_EQ(a.per_episode[e].metrics.collisions(), b.per_episode[e].metrics.collisions());
    success += a.per_episode[e].metrics.success_rate();
  }
  EXPECT_NEAR(a.success_rate.mean, success / 5, 1e-9);
  EXPECT_GT(a.collisions.mean, 0.0);  // 8 robots walking randomly on a small floor collide
}

TEST(Evaluation, TableAndJsonCarryEveryColumn) {
  const RunSetup setup = small_setup();
  RandomController r;
  EvalOptions opt;
  opt.episodes = 2;
  const std::vector<MethodSummary> s = {evaluate(setup, r, opt)};
  const std::string table = format_table(s);
  for (const char* col :
       {"success %", "all-success %", "makespan", "sum of costs", "SoC / shortest", "collisions",
        "avg path", "decision ms", "solve s", "timeouts"}) {
    EXPECT_NE(table.find(col), std::string::npos) << col;
  }
  const std::string json = eval_json(setup, opt, s);
  for (const char* key :
       {"\"tasks\"", "\"methods\"", "\"random\"", "\"episodes\": 2", "\"success_rate\"",
        "\"all_success_rate\"", "\"makespan\"", "\"sum_of_costs\"", "\"soc_over_shortest\"",
        "\"collisions\"", "\"avg_path_length\"", "\"decision_ms\"", "\"solve_s\"", "\"timeouts\"",
        "\"mean\"", "\"std\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
}

TEST(Evaluation, UnknownMethodIsAnInputError) {
  EXPECT_THROW(make_controller("telepathy"), InputError);
  EXPECT_EQ(make_controller("random")->name(), "random");
}

}  // namespace
}  // namespace gp
