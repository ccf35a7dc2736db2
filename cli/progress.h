#pragma once
// Progress of `graphprox eval` and `plan` on stderr, so long runs (CBS with
// long limits) are not silent. On a terminal one line is redrawn every
// second and after each episode: method, episode i/N, elapsed time and ETA.
// Elsewhere (a pipe, a log file) one line per finished episode: method,
// episode, success, makespan and its seconds. Never touches stdout.

#include <CLI/CLI.hpp>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>

#include "eval/evaluation.h"

namespace gp::cli {

// Registers --quiet on a command that shows progress.
void add_quiet_flag(CLI::App& cmd, bool& quiet);

class Progress {
 public:
  // `command` prefixes every line ("eval", "plan"). Shows nothing when
  // `quiet` or when the log level is above info (--log-level warn).
  Progress(std::string command, bool quiet);
  // The same, with where to write and whether that is a terminal spelled out.
  Progress(std::string command, bool quiet, std::FILE* out, bool terminal);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Starts `episodes` episodes of `method` (the clock restarts).
  void begin(const std::string& method, int episodes);
  // Episode `e` (0-based) of the current method finished.
  void episode_done(int e, const EpisodeResult& result);
  // The method is done: a terminal's line is cleared for what follows.
  void end();

 private:
  void draw_locked();  // the terminal's line
  void tick();         // the terminal's redraw thread

  std::string command_;
  bool enabled_, terminal_;
  std::FILE* out_;
  std::mutex mu_;
  std::condition_variable wake_;
  bool running_ = false, stop_ = false;
  std::string method_;
  int episodes_ = 0, done_ = 0;
  double start_ = 0.0;  // steady clock seconds at begin()
  std::thread ticker_;
};

// The terminal line: "eval  cbs  episode 3/10  elapsed 1m 05s  ETA 2m 10s",
// episode counting the one under way; ETA from the mean of those done.
std::string progress_line(const std::string& command, const std::string& method, int done,
                          int episodes, double elapsed_s);
// The line per finished episode: "eval: cbs episode 3/10: success 96.0%
// (24/25), makespan 41, 0.52 s".
std::string episode_line(const std::string& command, const std::string& method, int e, int episodes,
                         const EpisodeResult& result);

}  // namespace gp::cli
