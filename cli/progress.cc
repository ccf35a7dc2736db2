#include "cli/progress.h"

#include <spdlog/spdlog.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <chrono>

#include "cli/monitor_view.h"

namespace gp::cli {
namespace {

double now_s() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

int stderr_width() {
  winsize ws{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) return ws.ws_col;
  return 80;
}

bool shown(bool quiet) {
  return !quiet && spdlog::default_logger()->level() <= spdlog::level::info;
}

}  // namespace

void add_quiet_flag(CLI::App& cmd, bool& quiet) {
  cmd.add_flag("--quiet", quiet, "No progress on stderr (as does --log-level warn)");
}

std::string progress_line(const std::string& command, const std::string& method, int done,
                          int episodes, double elapsed_s) {
  const int current = done < episodes ? done + 1 : episodes;
  std::string line = command + "  " + method + "  episode " + std::to_string(current) + "/" +
                     std::to_string(episodes) + "  elapsed " + format_duration(elapsed_s);
  if (done >= episodes) return line + "  done";
  const double eta = done > 0 ? elapsed_s / done * (episodes - done) : -1.0;
  return line + "  ETA " + format_duration(eta);
}

std::string episode_line(const std::string& command, const std::string& method, int e, int episodes,
                         const EpisodeResult& result) {
  const EpisodeMetrics& m = result.metrics;
  char buf[160];
  if (result.lifelong) {
    std::snprintf(buf, sizeof buf, ", %.3f s", result.solve_s);
  } else {
    std::snprintf(buf, sizeof buf, ": success %.1f%% (%d/%d), makespan %d, %.3f s",
                  m.success_rate(), m.arrived, m.robots, m.makespan, result.solve_s);
  }
  return command + ": " + method + " episode " + std::to_string(e + 1) + "/" +
         std::to_string(episodes) + (result.lifelong ? ": " + lifelong_summary(m) : "") + buf +
         (result.timed_out ? " (timed out)" : "");
}

Progress::Progress(std::string command, bool quiet)
    : Progress(std::move(command), quiet, stderr, isatty(STDERR_FILENO) != 0) {}

Progress::Progress(std::string command, bool quiet, std::FILE* out, bool terminal)
    : command_(std::move(command)), enabled_(shown(quiet)), terminal_(terminal), out_(out) {
  if (enabled_ && terminal_) ticker_ = std::thread([this] { tick(); });
}

Progress::~Progress() {
  end();
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  if (ticker_.joinable()) ticker_.join();
}

void Progress::begin(const std::string& method, int episodes) {
  std::lock_guard<std::mutex> lock(mu_);
  method_ = method;
  episodes_ = episodes;
  done_ = 0;
  start_ = now_s();
  running_ = true;
  if (enabled_ && terminal_) draw_locked();
}

void Progress::episode_done(int e, const EpisodeResult& result) {
  std::lock_guard<std::mutex> lock(mu_);
  done_ = e + 1;
  if (!enabled_) return;
  if (terminal_) {
    draw_locked();
  } else {
    std::fprintf(out_, "%s\n", episode_line(command_, method_, e, episodes_, result).c_str());
    std::fflush(out_);
  }
}

void Progress::end() {
  std::lock_guard<std::mutex> lock(mu_);
  if (running_ && enabled_ && terminal_) {
    std::fputs("\r\x1b[K", out_);
    std::fflush(out_);
  }
  running_ = false;
}

void Progress::draw_locked() {
  const std::string line = progress_line(command_, method_, done_, episodes_, now_s() - start_);
  std::fprintf(out_, "\r%s\x1b[K", fit_width(line, stderr_width() - 1).c_str());
  std::fflush(out_);
}

void Progress::tick() {
  std::unique_lock<std::mutex> lock(mu_);
  while (!stop_) {
    wake_.wait_for(lock, std::chrono::seconds(1));
    if (running_ && !stop_) draw_locked();
  }
}

}  // namespace gp::cli
