// A picture's legend (episode_svg.h): entries of a small SVG shape and a
// label, laid out in rows that wrap at the picture's width.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace gp::svg {

constexpr double kLegendRowPx = 22.0;  // one row of legend entries

// Characters a UTF-8 string shows (its code points), for width estimates.
size_t code_points(const std::string& s);

struct LegendEntry {
  std::string shape;  // SVG drawn around (0, 0), about 12 px across
  std::string text;
  double width() const;  // of shape, gap and text in the 12 px legend font
};

// Appends the entries as <g class="legend-entries"> from x = left, baseline
// top_y, wrapping before right; returns the number of rows.
int draw_legend(const std::vector<LegendEntry>& entries, double left, double right, double top_y,
                std::string& out);

}  // namespace gp::svg
