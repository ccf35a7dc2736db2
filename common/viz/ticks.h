#pragma once
// Axis ticks for plots: "nice" round values in 1-2-5 steps, and their labels
// with SI suffixes for large values (200k, 1.5M), so an axis reads at a glance.

#include <string>
#include <vector>

namespace gp::svg {

struct Ticks {
  double lo = 0, hi = 1;  // the axis range: the first and last tick
  double step = 1;        // 1, 2 or 5 times a power of ten
  std::vector<double> values;
};

// About `target` ticks (at least 2) covering [lo, hi], which are widened to
// multiples of the step. An empty or degenerate range (lo == hi, or not
// finite) is widened around its value first, so a constant or absent series
// still gets an axis.
Ticks nice_ticks(double lo, double hi, int target);

// The same ticks for an axis that ends at the data: where nice_ticks would
// run past `hi`, the ticks above it are dropped and the axis ends at hi
// itself (a 61,440-step run gets 0..60k ticks on an axis ending at 61,440,
// not one running to 80k).
Ticks data_ticks(double lo, double hi, int target);

// `v` labelled for an axis with the ticks' step: just enough decimals to tell
// neighbouring ticks apart, with a k, M or G suffix from 1000 on ("0",
// "500k", "1M", "1.5M"; "0.002", "-0.5").
std::string tick_label(double v, const Ticks& ticks);

}  // namespace gp::svg
