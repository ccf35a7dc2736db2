#include "viz/curve_plot.h"

#include <algorithm>
#include <cmath>

#include "viz/svg.h"
#include "viz/ticks.h"

namespace gp::viz {
namespace {

using svg::num;

// Layout in pixels (user units).
constexpr double kPad = 16;        // around the whole picture
constexpr double kTitleSize = 18;  // the title line
constexpr double kLegendRow = 20;  // one row of legend entries
constexpr double kCellW = 360;     // one panel, axes and labels included
constexpr double kCellH = 240;
constexpr double kPanelTop = 26;     // panel title above the plot area
constexpr double kPanelBottom = 42;  // x tick labels and the x axis title
constexpr double kPanelRight = 16;
constexpr double kTickSize = 11;
constexpr double kLineWidth = 1.6;
constexpr double kInset = 6;  // between the y range and the frame, so curves at 0 or 100 % show

// Pixel row of value `v` in a plot area from `y0`, `h` high.
double to_y(double v, const svg::Ticks& yt, double y0, double h) {
  return y0 + kInset + (yt.hi - v) / (yt.hi - yt.lo) * (h - 2 * kInset);
}

// Width of `text` at `size` px in a sans-serif font; generous (DejaVu Sans is
// wide), so labels laid out with it do not touch.
double text_width(const std::string& text, double size) {
  return 0.62 * size * static_cast<double>(text.size());
}

std::string text(double x, double y, const std::string& s, double size, const char* anchor,
                 const char* extra = "") {
  return "<text x=\"" + num(x, 1) + "\" y=\"" + num(y, 1) + "\" font-size=\"" + num(size, 1) +
         "\" text-anchor=\"" + anchor + "\"" + extra + ">" + svg::escape(s) + "</text>\n";
}

std::string line(double x1, double y1, double x2, double y2, const char* stroke) {
  return "<line x1=\"" + num(x1, 1) + "\" y1=\"" + num(y1, 1) + "\" x2=\"" + num(x2, 1) +
         "\" y2=\"" + num(y2, 1) + "\" stroke=\"" + stroke + "\" stroke-width=\"1\"/>\n";
}

bool finite(const CurvePoint& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// The y ticks of a panel: its data, widened to [y_min, y_max] when set.
svg::Ticks y_ticks(const CurvePanel& p, int target) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& s : p.series) {
    for (const CurvePoint& q : s) {
      if (!finite(q)) continue;
      lo = std::min(lo, q.y);
      hi = std::max(hi, q.y);
    }
  }
  if (std::isfinite(p.y_min)) lo = std::min(lo, p.y_min);
  if (std::isfinite(p.y_max)) hi = std::max(hi, p.y_max);
  if (!std::isfinite(lo)) lo = hi = 0;  // no data: an empty 0..1 axis
  return svg::nice_ticks(lo, hi, target);
}

// The shared x ticks: as many as fit `plot_w` with their labels apart.
svg::Ticks x_ticks(const CurvePlot& plot, double plot_w) {
  double lo = 0, hi = -INFINITY;
  for (const auto& p : plot.panels) {
    for (const auto& s : p.series) {
      for (const CurvePoint& q : s) {
        if (!finite(q)) continue;
        lo = std::min(lo, q.x);
        hi = std::max(hi, q.x);
      }
    }
  }
  if (!std::isfinite(hi)) hi = lo;
  svg::Ticks t;
  for (int target = static_cast<int>(plot_w / 60); target >= 2; --target) {
    t = svg::data_ticks(lo, hi, target);
    double widest = 0;
    for (double v : t.values)
      widest = std::max(widest, text_width(svg::tick_label(v, t), kTickSize));
    const double spacing = plot_w * t.step / (t.hi - t.lo);
    if (widest + 12 <= spacing) break;
  }
  return t;
}

// One run's points in a panel, in pixels.
std::string series_svg(const std::vector<CurvePoint>& pts, const std::string& run,
                       const std::string& colour, double x0, double y0, double w, double h,
                       const svg::Ticks& xt, const svg::Ticks& yt) {
  std::string coords;
  int n = 0;
  double last_x = 0, last_y = 0;
  for (const CurvePoint& q : pts) {
    if (!finite(q)) continue;
    last_x = x0 + (q.x - xt.lo) / (xt.hi - xt.lo) * w;
    last_y = to_y(q.y, yt, y0, h);
    coords += (n++ ? " " : "") + num(last_x, 1) + "," + num(last_y, 1);
  }
  if (n == 0) return "";
  const std::string title = "<title>" + svg::escape(run) + "</title>";
  if (n == 1) {
    return "<circle class=\"series\" cx=\"" + num(last_x, 1) + "\" cy=\"" + num(last_y, 1) +
           "\" r=\"2.5\" fill=\"" + colour + "\">" + title + "</circle>\n";
  }
  return "<polyline class=\"series\" fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"" +
         num(kLineWidth, 1) + "\" stroke-linejoin=\"round\" points=\"" + coords + "\">" + title +
         "</polyline>\n";
}

// The legend rows: a line swatch and the name per run, wrapped to `width`.
std::string legend_svg(const std::vector<std::string>& runs, double x0, double y0, double width,
                       int* rows) {
  std::string out = "<g class=\"legend\">\n";
  double x = x0, y = y0;
  *rows = runs.empty() ? 0 : 1;
  for (size_t i = 0; i < runs.size(); ++i) {
    const double entry = 28 + text_width(runs[i], 12) + 18;
    if (x > x0 && x + entry > x0 + width) {
      x = x0;
      y += kLegendRow;
      ++*rows;
    }
    const std::string colour = svg::palette(static_cast<int>(i));
    out += "<line x1=\"" + num(x, 1) + "\" y1=\"" + num(y - 4, 1) + "\" x2=\"" + num(x + 22, 1) +
           "\" y2=\"" + num(y - 4, 1) + "\" stroke=\"" + colour + "\" stroke-width=\"3\"/>\n";
    out += text(x + 28, y, runs[i], 12, "start");
    x += entry;
  }
  return out + "</g>\n";
}

}  // namespace

std::string curve_plot_svg(const CurvePlot& plot) {
  const int columns =
      std::max(1, std::min<int>(plot.columns, std::max<size_t>(1, plot.panels.size())));
  const int rows_of_panels =
      static_cast<int>((plot.panels.size() + static_cast<size_t>(columns) - 1) / columns);
  // Wide enough for the title line, however few the panels.
  const double width = 2 * kPad + std::max(columns * kCellW, text_width(plot.title, kTitleSize));

  // Every panel's plot area has the same left edge: room for the widest y
  // tick label of any panel and the rotated y axis title.
  const double plot_h = kCellH - kPanelTop - kPanelBottom;
  std::vector<svg::Ticks> yts;
  double label_w = 0;
  for (const CurvePanel& p : plot.panels) {
    yts.push_back(y_ticks(p, static_cast<int>(plot_h / 40)));
    for (double v : yts.back().values)
      label_w = std::max(label_w, text_width(svg::tick_label(v, yts.back()), kTickSize));
  }
  const double left = 18 + label_w + 6;
  const double plot_w = kCellW - left - kPanelRight;
  const svg::Ticks xt = x_ticks(plot, plot_w);

  int legend_rows = 0;
  const double legend_y = kPad + kTitleSize + 22;
  const std::string legend = legend_svg(plot.runs, kPad, legend_y, width - 2 * kPad, &legend_rows);
  const double grid_y = legend_y + (legend_rows - 1) * kLegendRow + 14;
  const double height = grid_y + rows_of_panels * kCellH + kPad;

  std::string out = svg::open_document(width, height);
  out += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
  out +=
      text(kPad, kPad + kTitleSize - 2, plot.title, kTitleSize, "start", " font-weight=\"bold\"");
  out += legend;
  for (size_t i = 0; i < plot.panels.size(); ++i) {
    const CurvePanel& p = plot.panels[i];
    const svg::Ticks& yt = yts[i];
    const double cx = kPad + static_cast<double>(i % columns) * kCellW;
    const double cy = grid_y + static_cast<double>(i / columns) * kCellH;
    const double x0 = cx + left, y0 = cy + kPanelTop;
    out += "<g class=\"panel\">\n";
    out += text(x0 + plot_w / 2, cy + 16, p.title, 13, "middle", " font-weight=\"bold\"");
    out += "<rect x=\"" + num(x0, 1) + "\" y=\"" + num(y0, 1) + "\" width=\"" + num(plot_w, 1) +
           "\" height=\"" + num(plot_h, 1) + "\" fill=\"#fafafa\" stroke=\"#b0b0b0\"/>\n";
    for (double v : yt.values) {
      const double y = to_y(v, yt, y0, plot_h);
      out += line(x0, y, x0 + plot_w, y, "#e4e4e4");
      out += text(x0 - 5, y + 4, svg::tick_label(v, yt), kTickSize, "end", " fill=\"#444\"");
    }
    for (double v : xt.values) {
      const double x = x0 + (v - xt.lo) / (xt.hi - xt.lo) * plot_w;
      if (v != xt.lo && v != xt.hi) out += line(x, y0, x, y0 + plot_h, "#e4e4e4");
      out += line(x, y0 + plot_h, x, y0 + plot_h + 4, "#b0b0b0");
      out +=
          text(x, y0 + plot_h + 16, svg::tick_label(v, xt), kTickSize, "middle", " fill=\"#444\"");
    }
    out += text(x0 + plot_w / 2, y0 + plot_h + 33, plot.x_title, kTickSize, "middle",
                " fill=\"#666\"");
    const double ty = y0 + plot_h / 2;
    out += "<text transform=\"translate(" + num(cx + 12, 1) + "," + num(ty, 1) +
           ") rotate(-90)\" font-size=\"" + num(kTickSize, 1) +
           "\" text-anchor=\"middle\" fill=\"#666\">" + svg::escape(p.y_title) + "</text>\n";
    std::string curves;
    for (size_t r = 0; r < p.series.size() && r < plot.runs.size(); ++r) {
      curves += series_svg(p.series[r], plot.runs[r], svg::palette(static_cast<int>(r)), x0, y0,
                           plot_w, plot_h, xt, yt);
    }
    if (curves.empty()) {
      curves = text(x0 + plot_w / 2, ty + 4, "no data", 12, "middle",
                    " fill=\"#999\" font-style=\"italic\"");
    }
    out += curves + "</g>\n";
  }
  out += svg::kCloseDocument;
  return out;
}

}  // namespace gp::viz
