#include "viz/episode_svg.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "viz/legend.h"
#include "viz/map_svg.h"
#include "viz/smil.h"
#include "viz/svg.h"

namespace gp {
namespace {

using svg::cells_path;
using svg::code_points;
using svg::draw_legend;
using svg::has_cells;
using svg::kLegendRowPx;
using svg::LegendEntry;
using svg::linear_animation;
using svg::num;
using svg::opacity_animation;
using svg::Point;
using svg::Timeline;

constexpr double kHeaderPx = 52.0;
constexpr double kMinWidthPx = 480.0;
constexpr double kTitleCharPx = 9.0;  // of the 15 px bold header font, generously
const char* const kBlockedColour = "#e0201b";

int pick_cell_px(const GridMap& map) {
  // About 1600 px across for wide maps, at most 24 px per cell, but small
  // floors get up to 64 px so they are at least kMinWidthPx across; even, so
  // cell centres fall on whole pixels.
  const int w = std::max(map.width(), 1);
  const int c = std::clamp(1600 / w, 6, 24);
  if (w * c >= kMinWidthPx) return c - c % 2;
  const int small = std::min(64, static_cast<int>(std::ceil(kMinWidthPx / w)));
  return small + small % 2;
}

std::string status_line(const EpisodeTrace& trace, int t) {
  const int last = trace.frames() - 1;
  const int64_t collisions = trace.collisions(t);
  std::string s = "step " + std::to_string(t) + "/" + std::to_string(last) + " · ";
  if (trace.lifelong()) {
    s += std::to_string(trace.arrived(t)) + " goals reached";
  } else {
    s += std::to_string(trace.arrived(t)) + "/" + std::to_string(trace.robots()) + " arrived";
  }
  s += " · " + std::to_string(collisions) + (collisions == 1 ? " collision" : " collisions");
  if (t == last && !trace.lifelong()) {
    const EpisodeMetrics& m = trace.metrics();
    if (m.all_arrived()) {
      s += " · makespan " + std::to_string(m.makespan);
    } else if (m.steps >= m.max_steps) {
      s += " · time limit";
    }
  }
  return s;
}

class EpisodeDrawing {
 public:
  EpisodeDrawing(const GridMap& map, const EpisodeTrace& trace, const EpisodeSvgOptions& o)
      : map_(map), trace_(trace), o_(o), still_(o.still_frame >= 0) {
    c_ = o.cell_px > 0 ? o.cell_px : pick_cell_px(map);
    floor_w_ = double(map.width()) * c_;
    floor_h_ = double(map.height()) * c_;
    const std::vector<LegendEntry> entries = legend_entries();
    double widest = 0;
    for (const LegendEntry& e : entries) widest = std::max(widest, e.width());
    width_ =
        std::max({floor_w_, kMinWidthPx, 16 + widest, 16 + kTitleCharPx * code_points(o.title)});
    legend_rows_ = draw_legend(entries, 8, width_ - 8, kHeaderPx + floor_h_ + 19, legend_);
    const int frames = trace.frames();
    tl_ = {frames, o.step_seconds,
           std::max((frames - 1) * o.step_seconds + o.hold_seconds, o.step_seconds)};
  }

  std::string draw() {
    std::string out =
        svg::open_document(width_, kHeaderPx + floor_h_ + 8 + kLegendRowPx * legend_rows_);
    out += "<title>" + svg::escape(o_.title) + "</title>\n";
    out +=
        "<style>.head{font-size:15px;font-weight:bold;fill:#222}"
        ".status{font-size:13px;fill:#333}.legend{font-size:12px;fill:#333}"
        ".label{font-size:" +
        num(label_px(), 1) + "px;text-anchor:middle}</style>\n";
    out += "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n";
    header(out);
    out += "<g transform=\"translate(0 " + num(kHeaderPx) + ")\">\n";
    floor(out);
    for (int i = 0; i < trace_.robots(); ++i) goal(out, i);
    for (int i = 0; i < trace_.robots(); ++i) trail(out, i);
    for (int i = 0; i < trace_.robots(); ++i) robot(out, i);
    out += "</g>\n";
    out += legend_;
    out += svg::kCloseDocument;
    return out;
  }

 private:
  int frame_shown() const { return still_ ? o_.still_frame : 0; }
  Point centre(int node) const {
    return {(map_.x_of(node) + 0.5) * c_, (map_.y_of(node) + 0.5) * c_};
  }
  static std::string xy(const Point& p) { return num(p[0], 1) + " " + num(p[1], 1); }
  std::string translate(const Point& p) const { return "translate(" + xy(p) + ")"; }
  Point position(int robot, int t) const { return centre(trace_.positions(t)[robot]); }

  void header(std::string& out) const {
    out += "<text class=\"head\" x=\"8\" y=\"20\">" + svg::escape(o_.title) + "</text>\n";
    // The status line of every frame, stacked; a discrete translate shows
    // the current one through a clip.
    constexpr double kLine = 20.0;
    out += "<clipPath id=\"status-clip\"><rect x=\"0\" y=\"28\" width=\"" + num(width_) +
           "\" height=\"" + num(kLine) + "\"/></clipPath>\n<g clip-path=\"url(#status-clip)\">";
    if (still_) {
      out += "<text class=\"status\" x=\"8\" y=\"42\">" +
             svg::escape(status_line(trace_, o_.still_frame)) + "</text></g>\n";
    } else {
      std::string values, keys;
      for (int t = 0; t < trace_.frames(); ++t) {
        values += std::string(t ? ";" : "") + "0 " + num(-kLine * t, 1);
        keys += std::string(t ? ";" : "") + tl_.key(t);
      }
      out +=
          "<g><animateTransform attributeName=\"transform\" type=\"translate\" "
          "calcMode=\"discrete\" values=\"" +
          values + "\" keyTimes=\"" + keys + "\"" + tl_.timing() + "/>\n";
      for (int t = 0; t < trace_.frames(); ++t)
        out += "<text class=\"status\" x=\"8\" y=\"" + num(42 + kLine * t, 1) + "\">" +
               svg::escape(status_line(trace_, t)) + "</text>\n";
      out += "</g></g>\n";
      // Playback progress.
      out += "<rect x=\"0\" y=\"" + num(kHeaderPx - 4) +
             "\" height=\"3\" width=\"0\" fill=\"#5b8def\"><animate attributeName=\"width\" "
             "values=\"0;" +
             num(width_) + ";" + num(width_) + "\" keyTimes=\"0;" + tl_.key(trace_.frames() - 1) +
             ";1\"" + tl_.timing() + "/></rect>\n";
    }
  }

  void floor(std::string& out) const {
    const std::string w = num(floor_w_), h = num(floor_h_);
    out += "<rect class=\"aisle\" width=\"" + w + "\" height=\"" + h + "\" fill=\"#f4f0e6\"/>\n";
    if (c_ >= 10) {
      out += "<pattern id=\"cells\" width=\"" + std::to_string(c_) + "\" height=\"" +
             std::to_string(c_) + "\" patternUnits=\"userSpaceOnUse\"><path d=\"M" +
             std::to_string(c_) + " 0H0V" + std::to_string(c_) +
             "\" fill=\"none\" stroke=\"#e2dccd\" stroke-width=\"1\"/></pattern>\n<rect width=\"" +
             w + "\" height=\"" + h + "\" fill=\"url(#cells)\"/>\n";
    }
    const std::string obstacles = cells_path(map_, Cell::kObstacle, c_);
    if (!obstacles.empty())
      out += "<path class=\"obstacle\" fill=\"#7b5d40\" d=\"" + obstacles + "\"/>\n";
    const std::string stations = cells_path(map_, Cell::kStation, c_);
    if (!stations.empty())
      out += "<path class=\"station\" fill=\"#b9dcf2\" stroke=\"#4a8cc2\" stroke-width=\"1\" d=\"" +
             stations + "\"/>\n";
  }

  void goal(std::string& out, int i) const {
    const double s = c_ * 0.6;
    const std::string colour = svg::palette(i);
    const int shown = frame_shown();
    out += "<rect class=\"goal\" data-robot=\"" + std::to_string(i) + "\" x=\"" + num(-s / 2, 1) +
           "\" y=\"" + num(-s / 2, 1) + "\" width=\"" + num(s, 1) + "\" height=\"" + num(s, 1) +
           "\" fill=\"" + colour + "\" fill-opacity=\"0.3\" stroke=\"" + colour +
           "\" stroke-width=\"" + num(std::max(1.0, c_ * 0.12), 1) + "\" transform=\"" +
           translate(centre(trace_.goals(shown)[i])) + "\">";
    if (!still_ && trace_.lifelong()) {
      // Lifelong goals jump when reached.
      std::string values, keys;
      int last = -1;
      for (int t = 0; t < trace_.frames(); ++t) {
        const int g = trace_.goals(t)[i];
        if (g == last) continue;
        values += std::string(values.empty() ? "" : ";") + xy(centre(g));
        keys += std::string(keys.empty() ? "" : ";") + tl_.key(t);
        last = g;
      }
      out +=
          "<animateTransform attributeName=\"transform\" type=\"translate\" "
          "calcMode=\"discrete\" values=\"" +
          values + "\" keyTimes=\"" + keys + "\"" + tl_.timing() + "/>";
    }
    out += "</rect>\n";
  }

  // The robot's path through the cells it moved to, dashed so that only the
  // stretch it covered in the last trail_steps steps shows: a moving robot
  // draws a tail, a waiting one loses it.
  void trail(std::string& out, int i) const {
    const int last = still_ ? o_.still_frame : trace_.frames() - 1;
    const int k = o_.trail_steps;
    std::vector<double> travelled(last + 1, 0.0);
    std::vector<Point> cells{position(i, 0)};  // where it was after each move
    std::vector<int> moved_at{0};              // the frame of each of those
    for (int t = 1; t <= last; ++t) {
      const bool moved = trace_.positions(t)[i] != trace_.positions(t - 1)[i];
      travelled[t] = travelled[t - 1] + (moved ? c_ : 0.0);
      if (moved) cells.push_back(position(i, t)), moved_at.push_back(t);
    }
    if (travelled[last] == 0.0 || k == 0) return;
    auto back = [&](int t) { return t - k < 0 ? 0.0 : travelled[t - k]; };
    const std::string head = "<polyline class=\"trail\" data-robot=\"" + std::to_string(i) +
                             "\" fill=\"none\" stroke=\"" + svg::palette(i) +
                             "\" stroke-opacity=\"0.55\" stroke-width=\"" +
                             num(std::max(1.5, c_ * 0.28), 1) + "\" stroke-linejoin=\"round\"";
    if (still_) {
      // The cells of the moves made in the last k steps, and the one before them.
      std::string points;
      size_t first = cells.size() - 1;
      while (first > 0 && moved_at[first] > last - k) --first;
      if (first + 1 == cells.size()) return;  // no move in the last k steps
      for (size_t j = first; j < cells.size(); ++j) points += (j > first ? " " : "") + xy(cells[j]);
      out += head + " points=\"" + points + "\"/>\n";
      return;
    }
    std::string points;
    for (size_t j = 0; j < cells.size(); ++j) points += (j ? " " : "") + xy(cells[j]);
    // Butt caps: a zero-length dash with round caps would draw a dot.
    const std::string gap = num(travelled[last] + c_);
    out += head + " stroke-linecap=\"butt\" stroke-dasharray=\"0 " + gap + "\" points=\"" + points +
           "\"><animate attributeName=\"stroke-dasharray\"" +
           linear_animation(
               tl_,
               [&](int t) {
                 return Point{travelled[t] - back(t), 0.0};
               },
               [&](const Point& p) { return num(p[0], 1) + " " + gap; }) +
           "/><animate attributeName=\"stroke-dashoffset\"" +
           linear_animation(
               tl_,
               [&](int t) {
                 return Point{-back(t), 0.0};
               },
               [](const Point& p) { return num(p[0], 1); }) +
           "/></polyline>\n";
  }

  void robot(std::string& out, int i) const {
    const int shown = frame_shown();
    out += "<g class=\"robot\" data-robot=\"" + std::to_string(i) + "\" transform=\"" +
           translate(position(i, shown)) + "\"><title>robot " + std::to_string(i) + ": start (" +
           std::to_string(map_.x_of(trace_.positions(0)[i])) + ", " +
           std::to_string(map_.y_of(trace_.positions(0)[i])) + "), goal (" +
           std::to_string(map_.x_of(trace_.goals(0)[i])) + ", " +
           std::to_string(map_.y_of(trace_.goals(0)[i])) + ")</title>";
    out += "<circle r=\"" + num(c_ * 0.42, 2) + "\" fill=\"" + svg::palette(i) +
           "\" stroke=\"#1d1d1d\" stroke-width=\"" + num(std::max(0.6, c_ * 0.06), 2) + "\"/>";
    // Digits are about 0.72 em tall and sit on the baseline: a baseline 0.36 em
    // below the centre centres them.
    if (c_ >= 16)
      out += "<text class=\"label\" y=\"" + num(0.36 * label_px(), 2) + "\" fill=\"" +
             svg::ink_on(svg::palette(i)) + "\">" + std::to_string(i) + "</text>";
    arrived_mark(out, i);
    blocked_ring(out, i);
    if (!still_) {
      out +=
          "<animateTransform attributeName=\"transform\" type=\"translate\" calcMode=\"linear\"" +
          linear_animation(
              tl_, [&](int t) { return position(i, t); }, xy) +
          "/>";
    }
    out += "</g>\n";
  }

  // Classic mode: the frame robot i first stood on its goal, -1 if it never
  // did (up to the frame shown, for a still).
  int arrival_frame(int i) const {
    if (trace_.lifelong()) return -1;
    const int last = still_ ? o_.still_frame : trace_.frames() - 1;
    for (int t = 0; t <= last; ++t)
      if (trace_.positions(t)[i] == trace_.goals(t)[i]) return t;
    return -1;
  }

  // A ring inside the robot, in its number's ink, from the frame it reached its goal.
  void arrived_mark(std::string& out, int i) const {
    const int arrival = arrival_frame(i);
    if (arrival < 0) return;
    const std::string dot = "<circle class=\"arrived\" r=\"" + num(c_ * 0.3, 2) +
                            "\" fill=\"none\" stroke=\"" + svg::ink_on(svg::palette(i)) +
                            "\" stroke-width=\"" + num(std::max(1.0, c_ * 0.09), 2) + "\"";
    if (still_) {
      out += dot + "/>";
    } else {
      out += dot + " opacity=\"0\">" + opacity_animation(tl_, [&](int t) { return t >= arrival; }) +
             "</circle>";
    }
  }

  // A red ring while a conflict blocks the robot's move: over the step that
  // was blocked and the one after, so a single block is visible.
  void blocked_ring(std::string& out, int i) const {
    auto blocked_at = [&](int t) { return t < trace_.frames() && trace_.blocked(t)[i] != 0; };
    auto on = [&](int t) { return blocked_at(t) || blocked_at(t + 1); };
    if (!ever_blocked(i) || (still_ && !blocked_at(o_.still_frame))) return;
    const std::string ring = "<circle class=\"blocked\" r=\"" + num(c_ * 0.62, 2) +
                             "\" fill=\"none\" stroke=\"" + kBlockedColour + "\" stroke-width=\"" +
                             num(std::max(1.2, c_ * 0.14), 2) + "\"";
    if (still_) {
      out += ring + "/>";
    } else {
      out += ring + " opacity=\"0\">" + opacity_animation(tl_, on) + "</circle>";
    }
  }

  bool ever_blocked(int i) const {
    for (int t = 1; t < trace_.frames(); ++t)
      if (trace_.blocked(t)[i]) return true;
    return false;
  }
  // Whether any robot shows a blocked ring (in the frame shown, for a still).
  bool any_blocked_ring() const {
    for (int i = 0; i < trace_.robots(); ++i) {
      if (still_ ? trace_.blocked(o_.still_frame)[i] != 0 : ever_blocked(i)) return true;
    }
    return false;
  }

  // What the picture shows, and only that.
  std::vector<LegendEntry> legend_entries() const {
    std::vector<LegendEntry> e;
    if (has_cells(map_, Cell::kObstacle))
      e.push_back({"<rect x=\"-6\" y=\"-6\" width=\"12\" height=\"12\" fill=\"#7b5d40\"/>",
                   o_.obstacle_label});
    e.push_back(
        {"<rect x=\"-6\" y=\"-6\" width=\"12\" height=\"12\" fill=\"#f4f0e6\" "
         "stroke=\"#ccc\"/>",
         "aisle"});
    if (has_cells(map_, Cell::kStation))
      e.push_back(
          {"<rect x=\"-6\" y=\"-6\" width=\"12\" height=\"12\" fill=\"#b9dcf2\" "
           "stroke=\"#4a8cc2\"/>",
           "station"});
    const std::string colour = svg::palette(0);
    e.push_back({"<circle r=\"5.5\" fill=\"" + colour + "\" stroke=\"#1d1d1d\"/>", "robot"});
    e.push_back({"<rect x=\"-4.5\" y=\"-4.5\" width=\"9\" height=\"9\" fill=\"" + colour +
                     "\" fill-opacity=\"0.3\" stroke=\"" + colour + "\" stroke-width=\"2\"/>",
                 "its goal"});
    bool arrived = false;
    for (int i = 0; i < trace_.robots() && !arrived; ++i) arrived = arrival_frame(i) >= 0;
    if (arrived)
      e.push_back({"<circle r=\"5.5\" fill=\"" + colour +
                       "\" stroke=\"#1d1d1d\"/><circle r=\"3.5\" fill=\"none\" stroke=\"" +
                       svg::ink_on(colour) + "\" stroke-width=\"1.3\"/>",
                   "arrived"});
    if (any_blocked_ring())
      e.push_back({std::string("<circle r=\"6\" fill=\"none\" stroke=\"") + kBlockedColour +
                       "\" stroke-width=\"2\"/>",
                   "move blocked by a conflict"});
    return e;
  }

  double label_px() const { return c_ * 0.5; }

  const GridMap& map_;
  const EpisodeTrace& trace_;
  const EpisodeSvgOptions& o_;
  const bool still_;
  int c_ = 0;
  double floor_w_ = 0, floor_h_ = 0, width_ = 0;
  std::string legend_;
  int legend_rows_ = 1;
  Timeline tl_{};
};

}  // namespace

std::string episode_svg(const GridMap& map, const EpisodeTrace& trace,
                        const EpisodeSvgOptions& options) {
  if (trace.frames() == 0) throw std::invalid_argument("episode_svg: the trace is empty");
  if (options.still_frame >= trace.frames())
    throw std::invalid_argument("episode_svg: frame " + std::to_string(options.still_frame) +
                                " is past the episode's last frame " +
                                std::to_string(trace.frames() - 1));
  if (!(options.step_seconds > 0.0) || !(options.hold_seconds >= 0.0) || options.trail_steps < 0 ||
      options.cell_px < 0)
    throw std::invalid_argument(
        "episode_svg: step time must be > 0, hold time, trail length and "
        "cell size >= 0");
  return EpisodeDrawing(map, trace, options).draw();
}

}  // namespace gp
