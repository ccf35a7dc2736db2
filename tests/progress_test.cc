// Progress of eval and plan (cli/progress.h): its line formats, one line per
// finished episode when stderr is not a terminal, a redrawn line when it is,
// nothing when quiet.

#include "cli/progress.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace gp::cli {
namespace {

EpisodeResult result(int arrived, int robots, int makespan, double seconds) {
  EpisodeResult r;
  r.metrics.robots = robots;
  r.metrics.arrived = arrived;
  r.metrics.makespan = makespan;
  r.solve_s = seconds;
  return r;
}

// What a Progress wrote to a temporary file.
template <class Use>
std::string written(bool quiet, bool terminal, Use use) {
  std::FILE* f = std::tmpfile();
  {
    Progress p("eval", quiet, f, terminal);
    use(p);
  }
  std::rewind(f);
  std::string out;
  char buf[512];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) out.append(buf, n);
  std::fclose(f);
  return out;
}

TEST(Progress, LineFormats) {
  EXPECT_EQ(progress_line("eval", "cbs", 0, 10, 5),
            "eval  cbs  episode 1/10  elapsed 5s  ETA unknown");
  EXPECT_EQ(progress_line("eval", "cbs", 2, 10, 60),
            "eval  cbs  episode 3/10  elapsed 1m 00s  ETA 4m 00s");
  EXPECT_EQ(progress_line("plan", "pibt", 1, 1, 3), "plan  pibt  episode 1/1  elapsed 3s  done");
  EXPECT_EQ(episode_line("eval", "pibt", 2, 10, result(24, 25, 41, 0.5)),
            "eval: pibt episode 3/10: success 96.0% (24/25), makespan 41, 0.500 s");
  EpisodeResult timed_out = result(0, 5, 500, 2);
  timed_out.timed_out = true;
  EXPECT_EQ(episode_line("plan", "cbs", 0, 1, timed_out),
            "plan: cbs episode 1/1: success 0.0% (0/5), makespan 500, 2.000 s (timed out)");
}

TEST(Progress, OneLinePerEpisodeOffATerminal) {
  const std::string out = written(false, false, [](Progress& p) {
    p.begin("random", 2);
    p.episode_done(0, result(1, 2, 500, 0.25));
    p.episode_done(1, result(2, 2, 40, 0.125));
    p.end();
    p.begin("greedy", 1);
    p.episode_done(0, result(2, 2, 30, 0.5));
  });
  EXPECT_EQ(out,
            "eval: random episode 1/2: success 50.0% (1/2), makespan 500, 0.250 s\n"
            "eval: random episode 2/2: success 100.0% (2/2), makespan 40, 0.125 s\n"
            "eval: greedy episode 1/1: success 100.0% (2/2), makespan 30, 0.500 s\n");
}

TEST(Progress, QuietWritesNothing) {
  EXPECT_EQ(written(true, false,
                    [](Progress& p) {
                      p.begin("random", 1);
                      p.episode_done(0, result(1, 1, 3, 0.1));
                    }),
            "");
  EXPECT_EQ(written(true, true, [](Progress& p) { p.begin("random", 1); }), "");
}

TEST(Progress, ATerminalGetsOneRedrawnLineClearedAtTheEnd) {
  const std::string out = written(false, true, [](Progress& p) {
    p.begin("cbs", 2);
    p.episode_done(0, result(1, 1, 3, 0.1));
    p.end();
  });
  EXPECT_EQ(out.find('\n'), std::string::npos) << out;
  EXPECT_EQ(out.rfind("\r", 0), 0u) << out;
  EXPECT_NE(out.find("eval  cbs  episode 1/2  elapsed"), std::string::npos) << out;
  EXPECT_NE(out.find("eval  cbs  episode 2/2  elapsed"), std::string::npos) << out;
  const std::string clear = "\r\x1b[K";
  EXPECT_EQ(out.substr(out.size() - clear.size()), clear);
}

}  // namespace
}  // namespace gp::cli
