// Rolling episode metrics (learner/episode_window.h): the last N episodes,
// averaged as docs/design.md defines the metrics.

#include "learner/episode_window.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gp {
namespace {

graphprox::proto::EpisodeSummary episode(uint32_t robots, uint32_t arrived, uint32_t makespan,
                                         uint64_t moves, uint64_t collisions = 0) {
  graphprox::proto::EpisodeSummary e;
  e.set_robots(robots);
  e.set_arrived(arrived);
  e.set_makespan(makespan);
  e.set_moves_of_arrived(moves);
  e.set_collisions(collisions);
  e.set_mean_return(0.5);
  return e;
}

TEST(EpisodeWindow, AveragesSuccessPerEpisodeAndPathLengthPerArrivedRobot) {
  EpisodeWindow w(10);
  w.add(episode(4, 4, 20, 40, 2));  // all home
  w.add(episode(4, 2, 50, 10, 0));  // half home, time limit 50
  const EpisodeAverages a = w.averages();
  EXPECT_EQ(a.episodes, 2u);
  EXPECT_DOUBLE_EQ(a.success_rate, 75.0);      // (100 + 50) / 2
  EXPECT_DOUBLE_EQ(a.all_success_rate, 50.0);  // one of two
  EXPECT_DOUBLE_EQ(a.makespan, 35.0);
  EXPECT_DOUBLE_EQ(a.collisions, 1.0);
  EXPECT_DOUBLE_EQ(a.avg_path_length, 50.0 / 6.0);  // moves of arrived / arrived, pooled
  EXPECT_DOUBLE_EQ(a.episode_return, 0.5);
}

TEST(EpisodeWindow, LifelongThroughputPoolsGoalsOverSteps) {
  EpisodeWindow w(10);
  graphprox::proto::EpisodeSummary a = episode(4, 1, 100, 0), b = episode(4, 3, 300, 0);
  a.set_steps(100);
  a.set_goals_reached(50);
  b.set_steps(300);
  b.set_goals_reached(250);
  a.set_lifelong(true);
  b.set_lifelong(true);
  w.add(a);
  w.add(b);
  w.add(episode(4, 4, 20, 40));  // one-shot, all home
  EXPECT_DOUBLE_EQ(w.averages().throughput, 300.0 / 400.0);
  // Success is the one-shot episodes' only: a lifelong end is just the time limit.
  EXPECT_DOUBLE_EQ(w.averages().success_rate, 100.0);
  EXPECT_DOUBLE_EQ(w.averages().makespan, 20.0);
  EpisodeWindow classic;
  classic.add(episode(4, 4, 20, 40));
  EXPECT_DOUBLE_EQ(classic.averages().throughput, 0.0);
}

TEST(EpisodeWindow, WalledOffRobotsAreAveragedOverTheOneShotEpisodes) {
  EpisodeWindow w(10);
  graphprox::proto::EpisodeSummary a = episode(10, 7, 500, 30), b = episode(10, 10, 80, 50);
  a.set_walled_off(3);
  graphprox::proto::EpisodeSummary lifelong = episode(10, 2, 256, 0);
  lifelong.set_lifelong(true);
  w.add(a);
  w.add(b);
  w.add(lifelong);
  EXPECT_DOUBLE_EQ(w.averages().walled_off, 1.5);  // (3 + 0) / 2
}

TEST(EpisodeWindow, KeepsOnlyTheLastEpisodesButCountsThemAll) {
  EpisodeWindow w(2);
  w.add(episode(2, 0, 9, 0));
  w.add(episode(2, 2, 5, 4));
  w.add(episode(2, 2, 7, 6));
  EXPECT_EQ(w.total(), 3u);
  EXPECT_EQ(w.size(), 2u);
  EXPECT_DOUBLE_EQ(w.averages().success_rate, 100.0);  // the failure fell out
  EXPECT_DOUBLE_EQ(w.averages().makespan, 6.0);
}

TEST(EpisodeWindow, NoArrivalsGiveNoPathLengthAndEmptyGivesZeros) {
  EpisodeWindow w;
  EXPECT_EQ(w.averages().episodes, 0u);
  EXPECT_DOUBLE_EQ(w.averages().success_rate, 0.0);
  w.add(episode(3, 0, 100, 0));
  EXPECT_TRUE(std::isnan(w.averages().avg_path_length));
}

TEST(EpisodeWindow, RestoreTakesTheWindowAndTheRunsTotal) {
  EpisodeWindow before(5);
  for (int i = 0; i < 3; ++i) before.add(episode(2, 1, 10, 3));
  google::protobuf::RepeatedPtrField<graphprox::proto::EpisodeSummary> saved(
      before.recent().begin(), before.recent().end());
  EpisodeWindow after(5);
  after.restore(saved, 1234);
  EXPECT_EQ(after.total(), 1234u);
  EXPECT_EQ(after.size(), 3u);
  EXPECT_DOUBLE_EQ(after.averages().success_rate, 50.0);
}

}  // namespace
}  // namespace gp
