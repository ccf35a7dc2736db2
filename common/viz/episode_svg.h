#pragma once
// An episode as an animated SVG: the floor (obstacles, aisles, stations), every
// robot in its own colour with its goal in the same colour, a short trail
// behind each robot, a red ring on a robot whose move a conflict blocked, a
// white ring inside a robot that arrived, and a step counter. SMIL animation, so it
// plays (in a loop) in any browser, also inside an <img>.
//
// Each robot is one moving element: <g class="robot" data-robot="i"> with one
// animateTransform; its trail is a <polyline class="trail"> of its path whose
// dash shows where it was over the last few steps (a robot that waits loses
// its tail), and its goal a <rect class="goal">. A robot's number is centred
// on its disc by an explicit baseline offset (no dominant-baseline, which
// renderers outside browsers ignore), in black or white, whichever contrasts
// more with the disc (svg::ink_on). The legend, below the floor, lists only
// what the picture shows and wraps to the floor's width, so the floor sets
// the width of the picture.

#include <string>

#include "sim/episode_trace.h"
#include "warehouse/grid_map.h"

namespace gp {

struct EpisodeSvgOptions {
  std::string title;          // the first header line
  double step_seconds = 0.2;  // playback time of one step
  double hold_seconds = 2.0;  // the last frame stays this long before the loop restarts
  int trail_steps = 4;        // the trail shows where the robot was this many steps back
  // >= 0: a still picture of that frame instead of the animation.
  int still_frame = -1;
  // Pixels per cell; 0 picks one from the map's size (wider maps get smaller cells).
  int cell_px = 0;
  // What the obstacles are, in the legend: "shelf" on a generated warehouse,
  // "obstacle" (the default) on a MovingAI or other map.
  std::string obstacle_label = "obstacle";
};

// Throws std::invalid_argument for an empty trace, a still frame outside the
// trace, or options out of range.
std::string episode_svg(const GridMap& map, const EpisodeTrace& trace,
                        const EpisodeSvgOptions& options);

}  // namespace gp
