#include "cli/monitor_view.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdio>

namespace gp::cli {
namespace {

constexpr double kRateWindowS = 60.0;
constexpr size_t kSuccessHistory = 240;

std::string printf_string(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string printf_string(const char* format, ...) {
  char buf[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

unsigned long long ull(uint64_t v) { return static_cast<unsigned long long>(v); }

struct Style {
  bool on;
  std::string bold(const std::string& s) const { return on ? "\x1b[1m" + s + "\x1b[0m" : s; }
  std::string dim(const std::string& s) const { return on ? "\x1b[2m" + s + "\x1b[0m" : s; }
  std::string red(const std::string& s) const { return on ? "\x1b[31m" + s + "\x1b[0m" : s; }
  std::string green(const std::string& s) const { return on ? "\x1b[32m" + s + "\x1b[0m" : s; }
};

std::string drops_text(const google::protobuf::Map<std::string, uint64_t>& dropped) {
  std::string s;
  for (const auto& [reason, n] : std::map<std::string, uint64_t>(dropped.begin(), dropped.end()))
    s += (s.empty() ? "" : " ") + reason + "=" + std::to_string(n);
  return s;
}

}  // namespace

void MonitorView::add(const graphprox::proto::Heartbeat& heartbeat) {
  heartbeats_[heartbeat.actor_id()] = heartbeat;
}

std::string MonitorView::refused_by(uint32_t id) const {
  const auto h = heartbeats_.find(id);
  return h == heartbeats_.end() ? "" : drops_text(h->second.dropped());
}

void MonitorView::add(const graphprox::proto::Status& status) {
  // A restarted learner counts its wall time from 0 again: start the rate afresh.
  if (!rate_window_.empty() && status.wall_s() < rate_window_.back().first) rate_window_.clear();
  rate_window_.emplace_back(status.wall_s(), status.env_steps());
  while (rate_window_.size() > 2 &&
         rate_window_.back().first - rate_window_[1].first >= kRateWindowS)
    rate_window_.pop_front();
  if (status.episodes() > 0) {
    success_.push_back(status.success_rate());
    if (success_.size() > kSuccessHistory) success_.pop_front();
  }
  last_ = status;
  ++statuses_;
}

double MonitorView::env_steps_per_s() const {
  if (rate_window_.size() >= 2) {
    const auto& [t0, s0] = rate_window_.front();
    const auto& [t1, s1] = rate_window_.back();
    if (t1 > t0 && s1 >= s0) return static_cast<double>(s1 - s0) / (t1 - t0);
  }
  return last_.wall_s() > 0 ? static_cast<double>(last_.env_steps()) / last_.wall_s() : 0.0;
}

double MonitorView::eta_s() const {
  if (last_.finished()) return 0.0;
  const double rate = env_steps_per_s();
  if (last_.env_step_budget() == 0 || rate <= 0.0) return -1.0;
  const double left = static_cast<double>(last_.env_step_budget()) -
                      static_cast<double>(std::min(last_.env_steps(), last_.env_step_budget()));
  return left / rate;
}

std::string MonitorView::dashboard(int width, bool colour) const {
  const Style st{colour};
  const auto& s = last_;
  std::vector<std::string> out;
  out.push_back(st.bold("GraphProx run " + s.run_id()) + " · " +
                graphprox::proto::LearnerPhase_Name(s.phase()) + " · v" +
                std::to_string(s.policy_version()) + " · " + std::to_string(s.updates()) +
                " updates · " + format_duration(s.wall_s()) + " of learner time");

  const double rate = env_steps_per_s();
  if (s.env_step_budget() > 0) {
    const double fraction = std::min(
        1.0, static_cast<double>(s.env_steps()) / static_cast<double>(s.env_step_budget()));
    const int bar = std::clamp(width - 60, 10, 50);
    const double eta = eta_s();
    out.push_back("progress  " + progress_bar(fraction, bar) +
                  printf_string(" %5.1f%%  ", 100 * fraction) + with_commas(s.env_steps()) + " / " +
                  with_commas(s.env_step_budget()) + " env steps");
    out.push_back(printf_string("          %.0f env steps/s · ETA ", rate) +
                  (s.finished() ? "done"
                   : eta < 0    ? "unknown"
                                : format_duration(eta)));
  } else {
    out.push_back("progress  " + with_commas(s.env_steps()) +
                  printf_string(" env steps (no budget) · %.0f env steps/s", rate));
  }

  if (s.episodes() == 0) {
    out.push_back("success   " + st.dim("no episode finished yet"));
  } else {
    const int spark = std::clamp(width - 58, 8, static_cast<int>(kSuccessHistory));
    const std::vector<double> history(success_.end() - std::min<size_t>(success_.size(), spark),
                                      success_.end());
    out.push_back(printf_string("success   %5.1f%% ", s.success_rate()) +
                  sparkline(history, 0.0, 100.0) +
                  printf_string("  all robots %.1f%% · %llu episodes", s.all_success_rate(),
                                ull(s.episodes())));
    out.push_back(
        printf_string("episode   makespan %.1f · collisions %.2f · path %.1f · return %.3f",
                      s.makespan(), s.collisions(), s.avg_path_length(), s.episode_return()) +
        (s.walled_off() > 0 ? printf_string(" · walled off %.2f", s.walled_off()) : "") +
        (s.throughput() > 0 ? printf_string(" · %.3f goals/step", s.throughput()) : ""));
  }
  out.push_back(
      printf_string("learner   policy loss %.4f · value loss %.4f · entropy %.3f · KL "
                    "%.4f · clip %.3f · ev %.3f",
                    s.policy_loss(), s.value_loss(), s.entropy(), s.approx_kl(), s.clip_fraction(),
                    s.explained_variance()));
  if (s.imitation_loss() > 0 || s.density_bound() > 0) {
    out.push_back(
        printf_string("imitation cross-entropy %.3f · agrees with the expert %.1f%% · "
                      "density bound %.3f",
                      s.imitation_loss(), 100.0 * s.expert_agreement(), s.density_bound()));
  }
  out.push_back(
      printf_string("          %.0f samples/s · lag %.0f/%.1f/%.0f · chunks %llu "
                    "received, %llu trained",
                    s.samples_per_s(), s.lag_min(), s.lag_mean(), s.lag_max(),
                    ull(s.chunks_received()), ull(s.chunks_trained())));
  if (const std::string lags = lag_text(s); !lags.empty()) out.push_back("lag       " + lags);
  if (s.ranks_size() > 0) {
    out.push_back(printf_string("ranks     %d learner ranks", s.ranks_size()));
    for (const auto& r : s.ranks()) {
      out.push_back(printf_string("  %3u  pid %-7u %-14s %llu chunks received, %llu trained",
                                  r.rank(), r.pid(), r.host().c_str(), ull(r.chunks_received()),
                                  ull(r.chunks_trained())));
    }
  }

  std::string actors = printf_string("actors    %u alive · ", s.actors_alive());
  const std::string lost = std::to_string(s.actors_lost()) + " lost";
  actors += (s.actors_lost() ? st.red(lost) : lost) + " · " + std::to_string(s.actor_restarts()) +
            " restarts";
  out.push_back(actors);
  for (const auto& a : s.actors()) {
    std::string refused = refused_by(a.actor_id());
    if (!refused.empty()) refused = " · refused " + refused;
    const std::string& name = graphprox::proto::ActorRunState_Name(a.state());
    const std::string state = a.alive() ? st.green(name) : st.red(name);
    out.push_back(printf_string("  %3u  pid %-7u %-14s ", a.actor_id(), a.pid(), a.host().c_str()) +
                  state +
                  printf_string("  v%llu  %.0f env steps/s  %llu chunks  idle %.0f%%  %u restarts",
                                ull(a.policy_version()), a.env_steps_per_s(), ull(a.chunks_sent()),
                                100.0 * a.idle_share(), a.restarts()) +
                  refused);
  }
  if (!s.dropped().empty()) out.push_back("dropped   " + st.red(drops_text(s.dropped())));

  std::string text;
  for (const std::string& line : out) text += fit_width(line, width) + "\n";
  return text;
}

std::string MonitorView::lines() const {
  const auto& s = last_;
  std::string text = printf_string(
      "[%7.0fs] %-8s v%llu updates %llu env steps %llu | success %.1f%% all %.1f%% makespan "
      "%.1f collisions %.2f path %.1f return %.3f (%llu episodes) | %.0f samples/s lag "
      "%.1f/%.1f/%.1f | pi %.4f v %.4f H %.3f kl %.4f clip %.3f ev %.3f | actors %u (%u lost)",
      s.wall_s(), graphprox::proto::LearnerPhase_Name(s.phase()).c_str(), ull(s.policy_version()),
      ull(s.updates()), ull(s.env_steps()), s.success_rate(), s.all_success_rate(), s.makespan(),
      s.collisions(), s.avg_path_length(), s.episode_return(), ull(s.episodes()), s.samples_per_s(),
      s.lag_min(), s.lag_mean(), s.lag_max(), s.policy_loss(), s.value_loss(), s.entropy(),
      s.approx_kl(), s.clip_fraction(), s.explained_variance(), s.actors_alive(), s.actors_lost());
  if (s.walled_off() > 0) text += printf_string(" | walled off %.2f", s.walled_off());
  if (s.throughput() > 0) text += printf_string(" | goals/step %.3f", s.throughput());
  if (s.imitation_loss() > 0 || s.density_bound() > 0) {
    text += printf_string(" | imitation %.4f agree %.3f density %.3f", s.imitation_loss(),
                          s.expert_agreement(), s.density_bound());
  }
  const double eta = eta_s();
  if (s.env_step_budget() > 0 && eta > 0) text += " | ETA " + format_duration(eta);
  text += "\n";
  // The learner's view of every actor (lost ones too), with what each
  // actor's own heartbeat says it refused.
  for (const auto& a : s.actors()) {
    std::string refused = refused_by(a.actor_id());
    if (!refused.empty()) refused = ", refused " + refused;
    text += printf_string(
                "           actor %u pid %u on %s: %s, v%llu, %.0f env steps/s, %llu chunks, idle "
                "%.0f%%, %u restarts",
                a.actor_id(), a.pid(), a.host().c_str(),
                graphprox::proto::ActorRunState_Name(a.state()).c_str(), ull(a.policy_version()),
                a.env_steps_per_s(), ull(a.chunks_sent()), 100.0 * a.idle_share(), a.restarts()) +
            refused + "\n";
  }
  if (const std::string lags = lag_text(s); !lags.empty()) text += "           lag: " + lags + "\n";
  for (const auto& r : s.ranks()) {
    text += printf_string(
        "           learner rank %u pid %u on %s: %llu chunks received, %llu "
        "trained\n",
        r.rank(), r.pid(), r.host().c_str(), ull(r.chunks_received()), ull(r.chunks_trained()));
  }
  if (!s.dropped().empty()) text += "           dropped: " + drops_text(s.dropped()) + "\n";
  return text;
}

std::string lag_text(const graphprox::proto::Status& s) {
  uint64_t total = 0;
  for (const uint64_t n : s.lag_chunks()) total += n;
  if (total == 0) return "";
  std::string out;
  for (int k = 0; k < s.lag_chunks_size(); ++k) {
    const bool stale = k + 1 == s.lag_chunks_size();
    out += (out.empty() ? "" : " · ") + (stale ? std::string("stale") : std::to_string(k)) +
           printf_string(" %.0f%%", 100.0 * static_cast<double>(s.lag_chunks(k)) / total);
  }
  return out + " of " + std::to_string(total) + " chunks";
}

std::string sparkline(const std::vector<double>& values, double lo, double hi) {
  static const char* const kBlocks[] = {"▁", "▂", "▃", "▄", "▅", "▆", "▇", "█"};
  std::string s;
  for (double v : values) {
    const double f = hi > lo && std::isfinite(v) ? std::clamp((v - lo) / (hi - lo), 0.0, 1.0) : 0.0;
    s += kBlocks[std::min(7, static_cast<int>(f * 8))];
  }
  return s;
}

std::string progress_bar(double fraction, int width) {
  static const char* const kEighths[] = {"", "▏", "▎", "▍", "▌", "▋", "▊", "▉"};
  const double f = std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 0.0;
  const int eighths = static_cast<int>(std::floor(f * width * 8));
  std::string s = "[";
  int cells = 0;
  for (; cells < eighths / 8; ++cells) s += "█";
  if (cells < width && eighths % 8) {
    s += kEighths[eighths % 8];
    ++cells;
  }
  s += std::string(width - cells, ' ') + "]";
  return s;
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "unknown";
  const long long t = std::llround(seconds);
  if (t < 60) return std::to_string(t) + "s";
  if (t < 3600) return printf_string("%lldm %02llds", t / 60, t % 60);
  if (t < 86400) return printf_string("%lldh %02lldm", t / 3600, t % 3600 / 60);
  return printf_string("%lldd %02lldh", t / 86400, t % 86400 / 3600);
}

std::string with_commas(uint64_t n) {
  std::string digits = std::to_string(n), s;
  for (size_t i = 0; i < digits.size(); ++i) {
    if (i && (digits.size() - i) % 3 == 0) s += ',';
    s += digits[i];
  }
  return s;
}

std::string fit_width(const std::string& line, int width) {
  std::string out;
  int columns = 0;
  bool styled = false;
  for (size_t i = 0; i < line.size();) {
    if (line[i] == '\x1b') {  // an ANSI sequence ESC [ ... letter takes no column
      size_t end = i + 1;
      while (end < line.size() && !std::isalpha(static_cast<unsigned char>(line[end]))) ++end;
      out.append(line, i, end + 1 - i);
      styled = true;
      i = end + 1;
      continue;
    }
    size_t len = 1;
    while (i + len < line.size() && (static_cast<unsigned char>(line[i + len]) & 0xC0) == 0x80)
      ++len;
    if (columns == width) {
      if (styled) out += "\x1b[0m";
      return out;
    }
    out.append(line, i, len);
    ++columns;
    i += len;
  }
  return out;
}

}  // namespace gp::cli
