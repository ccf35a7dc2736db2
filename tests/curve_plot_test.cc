// The learning-curve picture (common/viz/curve_plot.h) and its axis ticks
// (common/viz/ticks.h). Well-formedness is checked by plot_cli_test with a
// real XML parser; here: what is drawn, where, and the tick values.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "viz/curve_plot.h"
#include "viz/svg.h"
#include "viz/ticks.h"

namespace gp::viz {
namespace {

int count(const std::string& haystack, const std::string& needle) {
  int n = 0;
  for (size_t at = haystack.find(needle); at != std::string::npos;
       at = haystack.find(needle, at + needle.size()))
    ++n;
  return n;
}

std::vector<std::string> labels(const svg::Ticks& t) {
  std::vector<std::string> out;
  for (double v : t.values) out.push_back(svg::tick_label(v, t));
  return out;
}

// The text between each `<g class="panel">` and its `</g>`.
std::vector<std::string> panels_of(const std::string& svg) {
  std::vector<std::string> out;
  const std::string open = "<g class=\"panel\">";
  for (size_t at = svg.find(open); at != std::string::npos; at = svg.find(open, at + 1))
    out.push_back(svg.substr(at, svg.find("</g>", at) - at));
  return out;
}

CurvePlot two_runs() {
  CurvePlot plot;
  plot.title = "Learning curves";
  plot.x_title = "environment steps";
  plot.runs = {"graphprox", "mappo"};
  CurvePanel success{"success rate", "%", {}};
  success.y_min = 0, success.y_max = 100;
  success.series = {{{1000, 10}, {200000, 80}, {441344, 99.5}}, {{1000, 5}, {142336, 99.5}}};
  CurvePanel loss{"value loss", "loss", {}};
  loss.series = {{{1000, 1.7}, {441344, 0.1}}, {{1000, 1.6}, {142336, 0.2}}};
  plot.panels = {success, loss};
  return plot;
}

TEST(Ticks, OneTwoFiveStepsCoveringTheRange) {
  const svg::Ticks t = svg::nice_ticks(0, 441344, 5);
  EXPECT_DOUBLE_EQ(t.step, 100000);
  EXPECT_EQ(labels(t), (std::vector<std::string>{"0", "100k", "200k", "300k", "400k", "500k"}));
  const svg::Ticks m = svg::nice_ticks(0, 1.4e6, 4);
  EXPECT_EQ(labels(m), (std::vector<std::string>{"0", "500k", "1M", "1.5M"}));
  const svg::Ticks neg = svg::nice_ticks(-0.013, 0.004, 4);
  EXPECT_DOUBLE_EQ(neg.step, 0.005);
  EXPECT_EQ(labels(neg), (std::vector<std::string>{"-0.015", "-0.01", "-0.005", "0", "0.005"}));
  for (double step : {neg.step, m.step, t.step}) {
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    EXPECT_TRUE(std::fabs(mantissa - 1) < 1e-9 || std::fabs(mantissa - 2) < 1e-9 ||
                std::fabs(mantissa - 5) < 1e-9)
        << step;
  }
}

TEST(Ticks, ConstantEmptyAndNonFiniteRangesStillGetAnAxis) {
  for (const auto& [lo, hi] : std::vector<std::pair<double, double>>{
           {0, 0}, {1.5, 1.5}, {-3, -3}, {NAN, NAN}, {INFINITY, 1}, {1e-12, 1e-12}}) {
    const svg::Ticks t = svg::nice_ticks(lo, hi, 5);
    EXPECT_GE(t.values.size(), 2u) << lo;
    EXPECT_LT(t.lo, t.hi) << lo;
    EXPECT_TRUE(std::isfinite(t.lo) && std::isfinite(t.hi)) << lo;
    if (std::isfinite(lo) && std::isfinite(hi)) {
      EXPECT_LE(t.lo, lo);
      EXPECT_GE(t.hi, hi);
    }
  }
  EXPECT_EQ(labels(svg::nice_ticks(0, 0, 5)).front(), "0");
}

TEST(CurvePlot, OnePolylinePerRunPerPanelAndALegend) {
  const std::string svg = curve_plot_svg(two_runs());
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_EQ(count(svg, "<polyline class=\"series\""), 4);
  const std::vector<std::string> panels = panels_of(svg);
  ASSERT_EQ(panels.size(), 2u);
  for (const std::string& p : panels) {
    EXPECT_EQ(count(p, "<title>graphprox</title>"), 1);
    EXPECT_EQ(count(p, "<title>mappo</title>"), 1);
  }
  EXPECT_NE(panels[0].find("success rate"), std::string::npos);
  EXPECT_NE(panels[1].find("value loss"), std::string::npos);
  // The runs' colours and names in the legend, the shared x axis's ticks.
  EXPECT_NE(svg.find(">graphprox</text>"), std::string::npos);
  EXPECT_NE(svg.find(">mappo</text>"), std::string::npos);
  EXPECT_EQ(count(svg, "stroke=\"" + svg::palette(0) + "\""), 3);  // legend + 2 panels
  EXPECT_EQ(count(svg, "stroke=\"" + svg::palette(1) + "\""), 3);
  EXPECT_EQ(count(svg, ">400k</text>"), 2);
  EXPECT_EQ(count(svg, ">environment steps</text>"), 2);
  EXPECT_NE(svg.find(">Learning curves</text>"), std::string::npos);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);
}

TEST(CurvePlot, PointsStayInsideTheirPanel) {
  const std::string svg = curve_plot_svg(two_runs());
  const std::regex rect(
      R"re(<rect x="([\d.]+)" y="([\d.]+)" width="([\d.]+)" height="([\d.]+)")re");
  const std::regex points(R"re(points="([^"]*)")re");
  for (const std::string& p : panels_of(svg)) {
    std::smatch r;
    ASSERT_TRUE(std::regex_search(p, r, rect));
    const double x0 = std::stod(r[1]), y0 = std::stod(r[2]);
    const double x1 = x0 + std::stod(r[3]), y1 = y0 + std::stod(r[4]);
    int lines = 0;
    for (std::sregex_iterator it(p.begin(), p.end(), points), end; it != end; ++it, ++lines) {
      std::string list = (*it)[1];
      for (char& c : list) c = c == ',' ? ' ' : c;
      std::istringstream in(list);
      for (double x, y; in >> x >> y;) {
        EXPECT_GE(x, x0 - 0.1);
        EXPECT_LE(x, x1 + 0.1);
        EXPECT_GE(y, y0 - 0.1);
        EXPECT_LE(y, y1 + 0.1);
      }
    }
    EXPECT_EQ(lines, 2);
  }
}

TEST(CurvePlot, MissingRunsSinglePointsEmptyPanelsAndNonFiniteValues) {
  CurvePlot plot;
  plot.runs = {"a<b & \"c\"", "d"};
  CurvePanel one{"makespan", "steps", {{{5, 3}}, {}}};  // a's single point, nothing for d
  CurvePanel none{"entropy", "nats", {{}, {}}};
  CurvePanel odd{"kl", "KL", {{{1, NAN}, {2, INFINITY}, {3, 0.1}, {4, 0.2}}}};
  plot.panels = {one, none, odd};
  const std::string svg = curve_plot_svg(plot);
  const std::vector<std::string> panels = panels_of(svg);
  ASSERT_EQ(panels.size(), 3u);
  EXPECT_EQ(count(panels[0], "<circle class=\"series\""), 1);
  EXPECT_EQ(count(panels[0], "<polyline"), 0);
  EXPECT_NE(panels[1].find(">no data</text>"), std::string::npos);
  EXPECT_EQ(count(panels[2], "<polyline class=\"series\""), 1);
  EXPECT_NE(panels[2].find("<title>a&lt;b &amp; &quot;c&quot;</title>"), std::string::npos);
  EXPECT_EQ(svg.find("a<b"), std::string::npos);
  EXPECT_EQ(svg.find("nan"), std::string::npos);
}

TEST(CurvePlot, ALongLegendWrapsAboveThePanels) {
  CurvePlot plot = two_runs();
  plot.runs.clear();
  for (int i = 0; i < 12; ++i) plot.runs.push_back("a-rather-long-run-name-" + std::to_string(i));
  plot.panels[0].series.resize(12, {{0, 1}, {10, 2}});
  const std::string svg = curve_plot_svg(plot);
  // Every legend entry lies above the first panel's plot area.
  const double first_panel = std::stod(
      svg.substr(svg.find("y=\"", svg.find("<rect x=", svg.find("<g class=\"panel\">"))) + 3));
  const std::regex entry(R"re(<text x="[\d.]+" y="([\d.]+)"[^>]*>a-rather-long)re");
  int n = 0;
  std::set<double> rows;
  for (std::sregex_iterator it(svg.begin(), svg.end(), entry), end; it != end; ++it, ++n) {
    rows.insert(std::stod((*it)[1]));
    EXPECT_LT(std::stod((*it)[1]), first_panel);
  }
  EXPECT_EQ(n, 12);
  EXPECT_GT(rows.size(), 1u);  // wrapped
}

TEST(Ticks, DataTicksEndTheAxisAtTheData) {
  for (int target = 2; target <= 9; ++target) {
    SCOPED_TRACE(target);
    const svg::Ticks t = svg::data_ticks(0, 61440, target);
    EXPECT_DOUBLE_EQ(t.hi, 61440);  // not 80k
    EXPECT_DOUBLE_EQ(t.lo, 0);
    ASSERT_GE(t.values.size(), 2u);
    EXPECT_LE(t.values.back(), 61440);
    EXPECT_LT(61440 - t.values.back(), t.step);  // no more than one step without a tick
    // The nice ticks up to the data.
    const std::vector<double> nice = svg::nice_ticks(0, 61440, target).values;
    ASSERT_LE(t.values.size(), nice.size());
    EXPECT_TRUE(std::equal(t.values.begin(), t.values.end(), nice.begin()));
  }
  // A range that already ends on a tick, and degenerate ones, are nice_ticks'.
  EXPECT_EQ(labels(svg::data_ticks(0, 60000, 3)),
            (std::vector<std::string>{"0", "20k", "40k", "60k"}));
  EXPECT_DOUBLE_EQ(svg::data_ticks(5, 5, 4).hi, svg::nice_ticks(5, 5, 4).hi);
}

TEST(CurvePlot, TheXAxisEndsAtTheLastStep) {
  CurvePlot plot;
  plot.runs = {"run"};
  plot.panels = {CurvePanel{"success rate", "%", {{{0, 10}, {30000, 50}, {61440, 90}}}}};
  const std::string svg = curve_plot_svg(plot);
  EXPECT_EQ(svg.find(">80k</text>"), std::string::npos);
  EXPECT_NE(svg.find(">60k</text>"), std::string::npos);
  // The last point is on the plot area's right edge.
  const std::string panel = panels_of(svg).at(0);
  std::smatch r, pts;
  ASSERT_TRUE(std::regex_search(
      panel, r, std::regex(R"re(<rect x="([\d.]+)" y="[\d.]+" width="([\d.]+)")re")));
  ASSERT_TRUE(std::regex_search(panel, pts, std::regex(R"re(points="[^"]* ([\d.]+),[\d.]+")re")));
  EXPECT_NEAR(std::stod(pts[1]), std::stod(r[1]) + std::stod(r[2]), 0.1);
}

}  // namespace
}  // namespace gp::viz
