// SMIL animation attributes for SVG pictures (episode_svg.h): a timeline of
// frames, linear motion through only the frames where velocity changes, and
// discrete on/off opacity.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "viz/svg.h"

namespace gp::svg {

// Frame t plays at t * step; the last frame holds until the loop restarts.
struct Timeline {
  int frames;
  double step, dur;
  std::string key(int t) const { return num(t * step / dur, 6); }
  std::string timing() const { return " dur=\"" + num(dur, 3) + "s\" repeatCount=\"indefinite\""; }
};

using Point = std::array<double, 2>;

// Frames where a piecewise-linear motion changes velocity: linear
// interpolation between them reproduces every frame exactly.
template <class ValueAt>
std::vector<int> breakpoints(int frames, ValueAt value) {
  std::vector<int> keep{0};
  for (int t = 1; t + 1 < frames; ++t) {
    const Point a = value(t - 1), b = value(t), d = value(t + 1);
    if (b[0] - a[0] != d[0] - b[0] || b[1] - a[1] != d[1] - b[1]) keep.push_back(t);
  }
  if (frames > 1) keep.push_back(frames - 1);
  return keep;
}

// values/keyTimes of a linear animation through `value` at the breakpoints,
// holding the last value to the end.
template <class ValueAt, class Format>
std::string linear_animation(const Timeline& tl, ValueAt value, Format format) {
  std::string values, keys;
  for (int t : breakpoints(tl.frames, value)) {
    values += format(value(t)) + ";";
    keys += tl.key(t) + ";";
  }
  values += format(value(tl.frames - 1));
  keys += "1";
  return " values=\"" + values + "\" keyTimes=\"" + keys + "\"" + tl.timing();
}

// A discrete 0/1 opacity animation: `on(t)` for the interval starting at frame t.
template <class On>
std::string opacity_animation(const Timeline& tl, On on) {
  std::string values, keys;
  int last = -1;
  for (int t = 0; t < tl.frames; ++t) {
    const int v = on(t) ? 1 : 0;
    if (v == last) continue;
    values += std::string(values.empty() ? "" : ";") + std::to_string(v);
    keys += std::string(keys.empty() ? "" : ";") + tl.key(t);
    last = v;
  }
  return "<animate attributeName=\"opacity\" calcMode=\"discrete\" values=\"" + values +
         "\" keyTimes=\"" + keys + "\"" + tl.timing() + "/>";
}

}  // namespace gp::svg
