// The monitor's dashboard and plain lines from a sequence of statuses: the
// progress bar, the rate and ETA, the success sparkline, the actors and the
// drops, the learner ranks, and lines that fit the terminal.

#include "cli/monitor_view.h"

#include <gtest/gtest.h>

#include <map>
#include <sstream>
#include <string>

namespace gp::cli {
namespace {

using graphprox::proto::Heartbeat;
using graphprox::proto::Status;

Status status(double wall_s, uint64_t env_steps, uint64_t episodes, double success) {
  Status s;
  s.set_run_id("run-a");
  s.set_phase(graphprox::proto::training);
  s.set_wall_s(wall_s);
  s.set_env_steps(env_steps);
  s.set_env_step_budget(10000);
  s.set_episodes(episodes);
  s.set_success_rate(success);
  s.set_actors_alive(1);
  return s;
}

int columns(const std::string& line) {
  int n = 0;
  for (size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '\x1b') {
      while (i < line.size() && line[i] != 'm') ++i;
      continue;
    }
    n += (static_cast<unsigned char>(line[i]) & 0xC0) != 0x80;
  }
  return n;
}

TEST(MonitorViewTest, RateAndEtaFollowTheLastMinute) {
  MonitorView view;
  EXPECT_TRUE(view.empty());
  view.add(status(10, 1000, 0, 0));
  EXPECT_DOUBLE_EQ(view.env_steps_per_s(), 100.0);  // the run's average, one status so far
  view.add(status(20, 3000, 0, 0));
  EXPECT_DOUBLE_EQ(view.env_steps_per_s(), 200.0);
  EXPECT_DOUBLE_EQ(view.eta_s(), 7000.0 / 200.0);
  // Statuses older than a minute leave the window.
  for (int t = 30; t <= 100; t += 10) view.add(status(t, 3000 + 100 * (t - 20), 0, 0));
  EXPECT_DOUBLE_EQ(view.env_steps_per_s(), 100.0);
  // A restarted learner starts the window afresh.
  view.add(status(5, 9000, 0, 0));
  EXPECT_DOUBLE_EQ(view.env_steps_per_s(), 1800.0);
  Status done = status(6, 10000, 3, 100);
  done.set_finished(true);
  view.add(done);
  EXPECT_DOUBLE_EQ(view.eta_s(), 0.0);
  Status unbounded = status(7, 10000, 3, 100);
  unbounded.set_env_step_budget(0);
  view.add(unbounded);
  EXPECT_LT(view.eta_s(), 0.0);
}

TEST(MonitorViewTest, DashboardShowsProgressSuccessActorsAndDrops) {
  MonitorView view;
  view.add(status(10, 1000, 0, 0));
  EXPECT_NE(view.dashboard(100, false).find("no episode finished yet"), std::string::npos);
  for (int i = 1; i <= 4; ++i) view.add(status(10 + 10 * i, 1000 + 1000 * i, i, 25.0 * i));
  Status s = status(60, 6000, 5, 100);
  auto* a = s.add_actors();
  a->set_actor_id(3);
  a->set_pid(4242);
  a->set_host("node-b");
  a->set_alive(false);
  a->set_state(graphprox::proto::lost);
  a->set_policy_version(9);
  (*s.mutable_dropped())["stale"] = 2;
  s.set_actors_lost(1);
  Heartbeat h;
  h.set_actor_id(3);
  (*h.mutable_dropped())["weights_invalid"] = 1;
  view.add(h);
  view.add(s);
  const std::string text = view.dashboard(120, false);
  EXPECT_NE(text.find("GraphProx run run-a · training"), std::string::npos) << text;
  EXPECT_NE(text.find(" 60.0%  6,000 / 10,000 env steps"), std::string::npos) << text;
  EXPECT_NE(text.find("100 env steps/s · ETA 40s"), std::string::npos) << text;
  // Statuses with episodes, from 25 % to 100 %.
  EXPECT_NE(text.find("success   100.0% ▃▅▇██"), std::string::npos) << text;
  EXPECT_NE(text.find("pid 4242"), std::string::npos) << text;
  EXPECT_NE(text.find("lost  v9"), std::string::npos) << text;
  EXPECT_NE(text.find("refused weights_invalid=1"), std::string::npos) << text;
  EXPECT_NE(text.find("1 lost"), std::string::npos) << text;
  EXPECT_NE(text.find("dropped   stale=2"), std::string::npos) << text;
  EXPECT_EQ(text.find('\x1b'), std::string::npos) << "colour was off";
  EXPECT_NE(view.dashboard(120, true).find("\x1b[31m"), std::string::npos);

  // Every line fits the terminal, colours or not.
  for (int width : {40, 80}) {
    for (bool colour : {false, true}) {
      std::istringstream lines(view.dashboard(width, colour));
      for (std::string line; std::getline(lines, line);) EXPECT_LE(columns(line), width) << line;
    }
  }
  const std::string plain = view.lines();
  EXPECT_NE(plain.find("env steps 6000"), std::string::npos) << plain;
  EXPECT_NE(plain.find("actor 3 pid 4242 on node-b: lost"), std::string::npos) << plain;
  EXPECT_NE(plain.find("dropped: stale=2"), std::string::npos) << plain;
  EXPECT_NE(plain.find("ETA 40s"), std::string::npos) << plain;
}

TEST(MonitorViewTest, ImitationAndCurriculumShowOnlyWhenTheRunHasThem) {
  MonitorView view;
  Status s = status(60, 6000, 5, 100);
  view.add(s);
  EXPECT_EQ(view.dashboard(120, false).find("imitation"), std::string::npos);
  EXPECT_EQ(view.lines().find("imitation"), std::string::npos);
  s.set_imitation_loss(0.4321);
  s.set_expert_agreement(0.875);
  s.set_density_bound(0.07);
  view.add(s);
  const std::string text = view.dashboard(120, false);
  EXPECT_NE(text.find("cross-entropy 0.432 · agrees with the expert 87.5% · density bound 0.070"),
            std::string::npos)
      << text;
  EXPECT_NE(view.lines().find("imitation 0.4321 agree 0.875 density 0.070"), std::string::npos)
      << view.lines();
}

TEST(MonitorViewTest, LifelongThroughputShowsOnlyWhenTheRunHasIt) {
  MonitorView view;
  Status s = status(60, 6000, 5, 100);
  view.add(s);
  EXPECT_EQ(view.dashboard(120, false).find("goals/step"), std::string::npos);
  EXPECT_EQ(view.lines().find("goals/step"), std::string::npos);
  s.set_throughput(5.25);
  view.add(s);
  EXPECT_NE(view.dashboard(140, false).find("· 5.250 goals/step"), std::string::npos)
      << view.dashboard(140, false);
  EXPECT_NE(view.lines().find("| goals/step 5.250"), std::string::npos) << view.lines();
}

TEST(MonitorViewTest, WalledOffRobotsShowOnlyWhenThereAreSome) {
  MonitorView view;
  Status s = status(60, 6000, 5, 100);
  view.add(s);
  EXPECT_EQ(view.dashboard(120, false).find("walled off"), std::string::npos);
  EXPECT_EQ(view.lines().find("walled off"), std::string::npos);
  s.set_walled_off(1.25);
  view.add(s);
  EXPECT_NE(view.dashboard(140, false).find("· walled off 1.25"), std::string::npos)
      << view.dashboard(140, false);
  EXPECT_NE(view.lines().find("| walled off 1.25"), std::string::npos) << view.lines();
}

TEST(MonitorViewTest, LearnerRanksShowOnlyWhenThereAreSeveral) {
  MonitorView view;
  Status s = status(60, 6000, 5, 100);
  view.add(s);
  EXPECT_EQ(view.dashboard(120, false).find("learner ranks"), std::string::npos);
  for (uint32_t r = 0; r < 2; ++r) {
    graphprox::proto::LearnerRankState& rank = *s.add_ranks();
    rank.set_rank(r);
    rank.set_host("h" + std::to_string(r));
    rank.set_pid(100 + r);
    rank.set_chunks_received(40 + r);
    rank.set_chunks_trained(38 + r);
  }
  view.add(s);
  const std::string text = view.dashboard(120, false);
  EXPECT_NE(text.find("2 learner ranks"), std::string::npos) << text;
  EXPECT_NE(text.find("pid 101     h1             41 chunks received, 39 trained"),
            std::string::npos)
      << text;
  EXPECT_NE(view.lines().find("learner rank 1 pid 101 on h1: 41 chunks received, 39 trained"),
            std::string::npos)
      << view.lines();
}

TEST(MonitorViewTest, PolicyLagSharesAndIdleActorsShow) {
  MonitorView view;
  Status s = status(60, 6000, 5, 100);
  view.add(s);
  EXPECT_EQ(view.dashboard(120, false).find("lag       0"), std::string::npos)
      << "no lag line before any chunk";
  for (const uint64_t n : {60, 30, 0, 10}) s.add_lag_chunks(n);
  auto* a = s.add_actors();
  a->set_actor_id(1);
  a->set_alive(true);
  a->set_state(graphprox::proto::waiting_for_update);
  a->set_idle_share(0.35);
  view.add(s);
  const std::string text = view.dashboard(120, false);
  EXPECT_NE(text.find("lag       0 60% · 1 30% · 2 0% · stale 10% of 100 chunks"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("idle 35%"), std::string::npos) << text;
  EXPECT_NE(view.lines().find("lag: 0 60% · 1 30%"), std::string::npos) << view.lines();
  EXPECT_NE(view.lines().find("idle 35%"), std::string::npos) << view.lines();
}

TEST(MonitorViewTest, Helpers) {
  EXPECT_EQ(sparkline({0, 50, 100, -5, 200}, 0, 100), "▁▅█▁█");
  EXPECT_EQ(progress_bar(0.0, 4), "[    ]");
  EXPECT_EQ(progress_bar(0.5, 4), "[██  ]");
  EXPECT_EQ(progress_bar(0.56, 4), "[██▏ ]");
  EXPECT_EQ(progress_bar(1.0, 4), "[████]");
  EXPECT_EQ(progress_bar(7.0, 2), "[██]");
  EXPECT_EQ(format_duration(45), "45s");
  EXPECT_EQ(format_duration(725), "12m 05s");
  EXPECT_EQ(format_duration(3 * 3600 + 7 * 60), "3h 07m");
  EXPECT_EQ(format_duration(2 * 86400 + 4 * 3600), "2d 04h");
  EXPECT_EQ(format_duration(-1), "unknown");
  EXPECT_EQ(with_commas(0), "0");
  EXPECT_EQ(with_commas(1234567), "1,234,567");
  EXPECT_EQ(fit_width("ab▁▂cd", 4), "ab▁▂");
  EXPECT_EQ(fit_width("\x1b[1mabc\x1b[0m", 2), "\x1b[1mab\x1b[0m");
}

}  // namespace
}  // namespace gp::cli
