// EpisodeTrace records what the simulator did frame by frame, and
// episode_svg draws it: one moving element per robot, flags where they are
// due, a still frame without animation.

#include "viz/episode_svg.h"

#include <gtest/gtest.h>

#include <regex>
#include <stdexcept>
#include <string>

#include "sim/episode_trace.h"
#include "sim/warehouse_sim.h"
#include "test_maps.h"

namespace gp {
namespace {

int count(const std::string& text, const std::string& pattern) {
  const std::regex re(pattern);
  return static_cast<int>(
      std::distance(std::sregex_iterator(text.begin(), text.end(), re), std::sregex_iterator()));
}

class EpisodeSvgTest : public ::testing::Test {
 protected:
  // A corridor with a station at its west end and a shelf row below:
  // robots 0 and 1 face each other, robot 2 walks east to its goal.
  void SetUp() override {
    map_ = test::map_from_rows({"$......", "@@@.@@@", "......."});
    SimConfig config;
    config.max_steps = 8;
    sim_ = std::make_unique<WarehouseSim>(map_, config, 3, 1);
    Task task;
    task.starts = {map_->node_at(2, 0), map_->node_at(3, 0), map_->node_at(0, 2)};
    task.goals = {map_->node_at(5, 0), map_->node_at(0, 0), map_->node_at(2, 2)};
    sim_->reset(task);
    trace_.start(*sim_);
  }
  void step(uint8_t a0, uint8_t a1, uint8_t a2) {
    const uint8_t actions[3] = {a0, a1, a2};
    sim_->step(actions);
    trace_.record(*sim_);
  }

  std::shared_ptr<const GridMap> map_;
  std::unique_ptr<WarehouseSim> sim_;
  EpisodeTrace trace_;
};

TEST_F(EpisodeSvgTest, TraceRecordsPositionsBlocksArrivalsAndCollisions) {
  step(kEast, kWest, kEast);  // 0 and 1 swap: an edge conflict blocks both
  step(kWait, kWait, kEast);  // robot 2 arrives
  ASSERT_EQ(trace_.frames(), 3);
  EXPECT_EQ(trace_.blocked(0)[0], 0);
  EXPECT_EQ(trace_.blocked(1)[0], 1);
  EXPECT_EQ(trace_.blocked(1)[1], 1);
  EXPECT_EQ(trace_.blocked(1)[2], 0);
  EXPECT_EQ(trace_.blocked(2)[0], 0);
  EXPECT_EQ(trace_.positions(1)[0], map_->node_at(2, 0));  // stayed
  EXPECT_EQ(trace_.positions(1)[2], map_->node_at(1, 2));
  EXPECT_EQ(trace_.collisions(0), 0);
  EXPECT_EQ(trace_.collisions(2), 1);
  EXPECT_EQ(trace_.arrived(1), 0);
  EXPECT_EQ(trace_.arrived(2), 1);
  // start() begins afresh.
  sim_->reset(Task{{map_->node_at(0, 2), map_->node_at(6, 2), map_->node_at(6, 0)},
                   {map_->node_at(1, 2), map_->node_at(5, 2), map_->node_at(5, 0)}});
  trace_.start(*sim_);
  EXPECT_EQ(trace_.frames(), 1);
  EXPECT_EQ(trace_.blocked(0)[0], 0);
}

TEST_F(EpisodeSvgTest, AnimationHasOneMovingElementPerRobotAndTheFlags) {
  step(kEast, kWest, kEast);
  step(kWait, kWait, kEast);
  EpisodeSvgOptions options;
  options.title = "test <episode> & co";
  const std::string svg = episode_svg(*map_, trace_, options);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("test &lt;episode&gt; &amp; co"), std::string::npos);
  EXPECT_EQ(count(svg, "<g class=\"robot\""), 3);
  // One animateTransform per robot, one for the status lines.
  EXPECT_EQ(count(svg, "<animateTransform"), 4);
  EXPECT_EQ(count(svg, "<rect class=\"goal\""), 3);
  EXPECT_EQ(count(svg, "<polyline class=\"trail\""), 1);  // only robot 2 moved
  EXPECT_EQ(count(svg, "<circle class=\"blocked\""), 2);
  EXPECT_EQ(count(svg, "<circle class=\"arrived\""), 1);
  EXPECT_EQ(count(svg, "<text class=\"status\""), 3);
  EXPECT_NE(svg.find("step 2/2 · 1/3 arrived · 1 collision<"), std::string::npos);  // not over yet
  EXPECT_EQ(count(svg, "class=\"station\""), 1);
  // Every animation runs for the same loop: 2 steps of 0.2 s and a 2 s hold.
  EXPECT_EQ(count(svg, "dur=\"2.4s\" repeatCount=\"indefinite\""), count(svg, "<animate"));
}

TEST_F(EpisodeSvgTest, StraightRunsNeedOnlyTheirEndsAsKeyframes) {
  for (int t = 0; t < 5; ++t) step(kWait, kWait, t < 2 ? kEast : kWait);
  const std::string svg = episode_svg(*map_, trace_, {});
  // Robot 2 (24 px cells): x 0 -> 2 over steps 0..2, then still: keys at 0, 2, 5 and the hold.
  const std::regex robot2(
      "data-robot=\"2\" transform[^>]*>.*?<animateTransform[^>]*values=\"([^\"]*)\"");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, robot2));
  EXPECT_EQ(m[1].str(), "12 60;60 60;60 60;60 60");
  // Its trail covers the stretch of the last 4 steps: 0, 24, 48, 48, 48 then
  // 24 px as the tail catches up; the dash starts where it was 4 steps back.
  const std::regex trail2(
      "class=\"trail\" data-robot=\"2\"[^>]*><animate attributeName=\"stroke-dasharray\" "
      "values=\"([^\"]*)\"[^>]*/><animate attributeName=\"stroke-dashoffset\" values=\"([^\"]*)\"");
  ASSERT_TRUE(std::regex_search(svg, m, trail2)) << svg;
  EXPECT_EQ(m[1].str(), "0 72;48 72;48 72;24 72;24 72");
  EXPECT_EQ(m[2].str(), "0;0;-24;-24");
}

TEST_F(EpisodeSvgTest, StillFrameHasNoAnimation) {
  step(kEast, kWest, kEast);
  step(kWait, kWait, kEast);
  EpisodeSvgOptions options;
  options.still_frame = 1;
  const std::string svg = episode_svg(*map_, trace_, options);
  EXPECT_EQ(count(svg, "<animate"), 0);
  EXPECT_EQ(count(svg, "<g class=\"robot\""), 3);
  EXPECT_EQ(count(svg, "<circle class=\"blocked\""), 2);  // blocked in the step into frame 1
  EXPECT_EQ(count(svg, "<circle class=\"arrived\""), 0);  // robot 2 arrives in frame 2
  EXPECT_NE(svg.find("step 1/2 · 0/3 arrived · 1 collision"), std::string::npos);
  options.still_frame = 3;
  EXPECT_THROW(episode_svg(*map_, trace_, options), std::invalid_argument);
  EXPECT_THROW(episode_svg(*map_, EpisodeTrace{}, {}), std::invalid_argument);
}

TEST(EpisodeSvgLifelongTest, GoalsMoveWhenReached) {
  const auto map = test::map_from_rows({"....", "....", "...."});
  SimConfig config;
  config.max_steps = 6;
  config.lifelong_goals = true;
  WarehouseSim sim(map, config, 1, 7);
  sim.reset(Task{{map->node_at(0, 0)}, {map->node_at(1, 0)}});
  EpisodeTrace trace;
  trace.start(sim);
  const uint8_t east = kEast;
  sim.step(&east);  // reaches the goal and draws another
  trace.record(sim);
  EXPECT_EQ(trace.arrived(1), 1);
  EXPECT_NE(trace.goals(1)[0], trace.goals(0)[0]);
  const std::string svg = episode_svg(*map, trace, {});
  EXPECT_EQ(count(svg, "<animateTransform"), 3);  // robot, status, goal
  EXPECT_EQ(count(svg, "class=\"arrived\""), 0);
  EXPECT_NE(svg.find("1 goals reached"), std::string::npos);
}

}  // namespace
}  // namespace gp
