#include "viz/ticks.h"

#include <algorithm>
#include <cmath>

#include "viz/svg.h"

namespace gp::svg {

Ticks nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = hi = 0;
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo <= 1e-12 * std::max(std::fabs(lo), std::fabs(hi))) {
    // Constant: a small range around the value (0..1 for zero).
    const double pad = lo == 0 ? 1.0 : std::fabs(lo) * 0.1;
    lo = lo == 0 ? 0.0 : lo - pad;
    hi = hi + pad;
  }
  target = std::max(target, 2);
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double factor = norm < 1.5 ? 1 : norm < 3.5 ? 2 : norm < 7.5 ? 5 : 10;
  Ticks t;
  t.step = factor * mag;
  // Integer multiples of the step, so ticks print without rounding noise;
  // the small slack keeps a value a hair past a tick from adding one more.
  const double first = std::floor(lo / t.step + 1e-9), last = std::ceil(hi / t.step - 1e-9);
  for (double k = first; k <= last; ++k) t.values.push_back(k * t.step);
  if (t.values.size() < 2) t.values.push_back((last + 1) * t.step);
  t.lo = t.values.front();
  t.hi = t.values.back();
  return t;
}

Ticks data_ticks(double lo, double hi, int target) {
  if (lo > hi) std::swap(lo, hi);
  Ticks t = nice_ticks(lo, hi, target);
  if (!std::isfinite(hi) || !(hi > lo) || t.hi <= hi) return t;  // widened, or ends at hi
  const double slack = 1e-9 * t.step;
  while (t.values.size() > 2 && t.values.back() > hi + slack) t.values.pop_back();
  if (t.values.back() > hi + slack) return t;  // fewer than two ticks inside: keep them all
  t.hi = std::max(hi, t.values.back());
  return t;
}

std::string tick_label(double v, const Ticks& ticks) {
  if (std::fabs(v) < ticks.step * 1e-6) return "0";  // not -0 or 1e-17
  double scale = 1;
  const char* suffix = "";
  const double size = std::fabs(v);
  if (size >= 1e9) {
    scale = 1e9, suffix = "G";
  } else if (size >= 1e6) {
    scale = 1e6, suffix = "M";
  } else if (size >= 1e3) {
    scale = 1e3, suffix = "k";
  }
  // Enough decimals for the step in this label's unit: 1.5M, 200k, 0.005.
  const double step = ticks.step / scale;
  const int decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 9);
  return num(v / scale, decimals) + suffix;
}

}  // namespace gp::svg
