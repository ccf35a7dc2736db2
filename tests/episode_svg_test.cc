// EpisodeTrace records what the simulator did frame by frame, and
// episode_svg draws it: one moving element per robot, flags where they are
// due, a still frame without animation.

#include "viz/episode_svg.h"

#include <gtest/gtest.h>

#include <regex>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/episode_trace.h"
#include "sim/warehouse_sim.h"
#include "test_maps.h"
#include "viz/svg.h"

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
  EpisodeSvgOptions options;
  options.cell_px = 24;
  const std::string svg = episode_svg(*map_, trace_, options);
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

double attribute(const std::string& text, const std::string& tag_start, const std::string& name) {
  const size_t at = text.find(tag_start);
  if (at == std::string::npos) return -1;
  const std::regex re(name + "=\"([-\\d.]+)\"");
  std::smatch m;
  const std::string tag = text.substr(at, text.find('>', at) - at);
  return std::regex_search(tag, m, re) ? std::stod(m[1]) : -1;
}

// The legend's entries: the text of each <text class="legend">.
std::vector<std::string> legend_texts(const std::string& svg) {
  std::vector<std::string> out;
  const std::regex re("<text class=\"legend\" x=\"[^\"]*\" y=\"[^\"]*\">([^<]*)</text>");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), re); it != std::sregex_iterator();
       ++it)
    out.push_back((*it)[1]);
  return out;
}

TEST_F(EpisodeSvgTest, OnSmallFloorsTheFloorSetsTheWidthAndTheLegendWraps) {
  for (const int columns : {7, 12, 20, 40}) {
    SCOPED_TRACE(columns);
    const auto map = test::map_from_rows({std::string(columns, '.'), std::string(columns, '.')});
    SimConfig config;
    WarehouseSim sim(map, config, 2, 1);
    sim.reset(
        Task{{map->node_at(0, 0), map->node_at(0, 1)}, {map->node_at(1, 0), map->node_at(1, 1)}});
    EpisodeTrace trace;
    trace.start(sim);
    const std::string svg = episode_svg(*map, trace, {});
    const double width = attribute(svg, "<svg ", "width");
    const double floor = attribute(svg, "<rect class=\"aisle\"", "width");
    ASSERT_GT(floor, 0);
    EXPECT_GE(floor / width, 0.9) << "floor " << floor << " px of " << width;
    // Every legend entry ends inside the picture, on as many rows as it needs.
    const std::regex entry("<text class=\"legend\" x=\"([\\d.]+)\" y=\"([\\d.]+)\">([^<]*)<");
    for (auto it = std::sregex_iterator(svg.begin(), svg.end(), entry);
         it != std::sregex_iterator(); ++it) {
      const double x = std::stod((*it)[1]);
      EXPECT_LE(x + 7.0 * (*it)[3].length(), width) << (*it)[3];
      EXPECT_LT(std::stod((*it)[2]), attribute(svg, "<svg ", "height"));
    }
  }
}

TEST_F(EpisodeSvgTest, LegendListsOnlyWhatThePictureShows) {
  // The fixture's floor has stations and obstacles; robot 2 arrives, 0 and 1 are blocked.
  step(kEast, kWest, kEast);
  step(kWait, kWait, kEast);
  EpisodeSvgOptions options;
  EXPECT_EQ(legend_texts(episode_svg(*map_, trace_, options)),
            (std::vector<std::string>{"obstacle", "aisle", "station", "robot", "its goal",
                                      "arrived", "move blocked by a conflict"}));
  options.obstacle_label = "shelf";
  EXPECT_EQ(legend_texts(episode_svg(*map_, trace_, options)).front(), "shelf");

  // No obstacles, no stations, nobody arrives, nothing blocked.
  const auto open = test::map_from_rows({"....", "...."});
  WarehouseSim sim(open, SimConfig{}, 1, 1);
  sim.reset(Task{{open->node_at(0, 0)}, {open->node_at(3, 1)}});
  EpisodeTrace trace;
  trace.start(sim);
  const std::string svg = episode_svg(*open, trace, {});
  EXPECT_EQ(legend_texts(svg), (std::vector<std::string>{"aisle", "robot", "its goal"}));
  EXPECT_EQ(count(svg, "class=\"obstacle\""), 0);
  EXPECT_EQ(count(svg, "class=\"station\""), 0);
}

TEST(EpisodeSvgInk, NumbersAreBlackOrWhiteByWcagContrast) {
  EXPECT_EQ(svg::ink_on("#ffffff"), "#000000");
  EXPECT_EQ(svg::ink_on("#ffff00"), "#000000");  // yellow
  EXPECT_EQ(svg::ink_on("#36d13f"), "#000000");  // a light green
  EXPECT_EQ(svg::ink_on("#000080"), "#ffffff");  // navy
  EXPECT_EQ(svg::ink_on("#e0201b"), "#ffffff");  // red: 4.8 with white against 4.4 with black
  EXPECT_NEAR(svg::contrast_ratio("#000000", "#ffffff"), 21.0, 1e-9);
  EXPECT_NEAR(svg::relative_luminance("#808080"), 0.2158605, 1e-6);
  int black = 0;
  for (int i = 0; i < 60; ++i) {
    const std::string disc = svg::palette(i), ink = svg::ink_on(disc);
    const std::string other = ink == "#000000" ? "#ffffff" : "#000000";
    EXPECT_GE(svg::contrast_ratio(disc, ink), svg::contrast_ratio(disc, other)) << disc;
    black += ink == "#000000";
  }
  EXPECT_GT(black, 0) << "some palette colours are light";
  EXPECT_LT(black, 60) << "some are dark";
}

TEST_F(EpisodeSvgTest, RobotNumbersAreCentredByOffsetInTheirInk) {
  EpisodeSvgOptions options;
  options.cell_px = 24;
  const std::string svg = episode_svg(*map_, trace_, options);
  EXPECT_EQ(svg.find("dominant-baseline"), std::string::npos);
  const std::regex label(
      "<circle r=\"[^\"]*\" fill=\"(#[0-9a-f]{6})\"[^>]*/><text class=\"label\" "
      "y=\"([\\d.]+)\" fill=\"(#[0-9a-f]{6})\">(\\d+)</text>");
  int labels = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), label); it != std::sregex_iterator();
       ++it, ++labels) {
    EXPECT_EQ((*it)[3].str(), svg::ink_on((*it)[1].str()));
    EXPECT_DOUBLE_EQ(std::stod((*it)[2]), 0.36 * 12);  // 12 px digits, baseline 0.36 em down
  }
  EXPECT_EQ(labels, 3);
}

}  // namespace
}  // namespace gp
