#pragma once
// Learning curves as one static SVG picture: small multiples (one panel per
// metric, in a grid, sharing the x axis), each run one colour in every panel,
// a legend naming the runs above the panels (never over data) and a title
// line. Pure: named series in, the document out; `graphprox plot` reads the
// training logs into these.

#include <limits>
#include <string>
#include <vector>

namespace gp::viz {

struct CurvePoint {
  double x = 0, y = 0;
};

struct CurvePanel {
  std::string title;    // e.g. "success rate"
  std::string y_title;  // e.g. "% of robots"
  // Per run, in CurvePlot::runs order (missing trailing runs have no data).
  // Points in x order; non-finite points are left out. A run with no points
  // draws nothing in this panel; a panel with none at all says "no data".
  std::vector<std::vector<CurvePoint>> series;
  // When finite, the y axis covers at least [y_min, y_max] (0..100 for a
  // percentage); the data widens it if it falls outside.
  double y_min = std::numeric_limits<double>::quiet_NaN();
  double y_max = std::numeric_limits<double>::quiet_NaN();
};

struct CurvePlot {
  std::string title;
  std::string x_title;            // e.g. "environment steps"
  std::vector<std::string> runs;  // legend names; run i is drawn in svg::palette(i)
  std::vector<CurvePanel> panels;
  int columns = 3;  // panels per row
};

// The SVG document. Each run's data in a panel is one <polyline
// class="series"> (a <circle> for a single point) whose <title> names the run
// (a browser shows it on hover). Every panel's x axis spans the same range:
// from 0 (or the smallest x, when negative) to the largest x of any panel.
std::string curve_plot_svg(const CurvePlot& plot);

}  // namespace gp::viz
