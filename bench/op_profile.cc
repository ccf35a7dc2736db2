#include "bench/op_profile.h"

#include <torch/csrc/autograd/profiler_legacy.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <utility>

namespace gp::bench {

namespace prof = torch::autograd::profiler;

OpProfile profile_ops(const std::function<void()>& fn, int calls) {
  fn();
  prof::enableProfilerLegacy(torch::profiler::impl::ProfilerConfig(prof::ProfilerState::CPU));
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < calls; ++i) fn();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const prof::thread_event_lists lists = prof::disableProfilerLegacy();

  // Per thread, push and pop events nest; self = own span - children's spans.
  struct Open {
    const prof::LegacyEvent* push;
    double child_us;
  };
  std::map<std::string, std::pair<double, double>> by_name;  // self us, calls
  for (const auto& events : lists) {
    std::vector<Open> stack;
    for (const prof::LegacyEvent& e : events) {
      if (e.kind() == prof::EventKind::PushRange) {
        stack.push_back({&e, 0.0});
      } else if (e.kind() == prof::EventKind::PopRange && !stack.empty()) {
        const Open open = stack.back();
        stack.pop_back();
        const double span = open.push->cpuElapsedUs(e);
        auto& slot = by_name[open.push->name()];
        slot.first += span - open.child_us;
        slot.second += 1;
        if (!stack.empty()) stack.back().child_us += span;
      }
    }
  }
  OpProfile out;
  out.wall_ms = 1e3 * wall / calls;
  for (const auto& [name, t] : by_name)
    out.ops.push_back({name, t.first / 1e3 / calls, t.second / calls});
  std::sort(out.ops.begin(), out.ops.end(),
            [](const OpTime& a, const OpTime& b) { return a.self_ms > b.self_ms; });
  return out;
}

void print_op_profile(const OpProfile& p, int rows) {
  double in_ops = 0;
  for (const OpTime& op : p.ops) in_ops += op.self_ms;
  std::printf("  %-40s %9s %7s %8s\n", "operator (self time)", "ms/call", "share", "calls");
  const int shown = std::min<int>(rows, static_cast<int>(p.ops.size()));
  for (int k = 0; k < shown; ++k) {
    const OpTime& op = p.ops[static_cast<size_t>(k)];
    std::printf("  %-40s %9.3f %6.1f%% %8.0f\n", op.name.c_str(), op.self_ms,
                100 * op.self_ms / p.wall_ms, op.calls);
  }
  double rest = 0;
  for (size_t k = static_cast<size_t>(shown); k < p.ops.size(); ++k) rest += p.ops[k].self_ms;
  std::printf("  %-40s %9.3f %6.1f%%\n", "(other operators)", rest, 100 * rest / p.wall_ms);
  std::printf("  %-40s %9.3f %6.1f%%\n", "(outside operators)", p.wall_ms - in_ops,
              100 * (p.wall_ms - in_ops) / p.wall_ms);
  std::printf("  %-40s %9.3f\n", "wall per call, under the profiler", p.wall_ms);
}

}  // namespace gp::bench
