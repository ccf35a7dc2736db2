#include "warehouse/floor_families.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "util/rng.h"
#include "warehouse/warehouse_generator.h"

namespace gp {
namespace {

// A family's draw before clean-up: the cells and what was drawn.
struct Draft {
  std::vector<Cell> cells;
  std::string name;
};

std::string fixed2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string size_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

int uniform_int(Rng& rng, int lo, int hi) {  // inclusive
  return lo + static_cast<int>(rng.below(static_cast<uint32_t>(hi - lo + 1)));
}

// Two decimals, so the name states the value used exactly.
double uniform_2dp(Rng& rng, double lo, double hi) {
  return std::round((lo + (hi - lo) * rng.uniform()) * 100.0) / 100.0;
}

template <typename T>
void shuffle(std::vector<T>& v, Rng& rng) {
  for (size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[rng.below(static_cast<uint32_t>(i))]);
}

// Turns every free cell outside the largest component into an obstacle.
void keep_largest(int w, int h, std::vector<Cell>& cells) {
  const GridMap probe(w, h, cells, "probe");
  for (int v = 0; v < probe.num_nodes(); ++v) {
    if (probe.component_of(v) != probe.largest_component())
      cells[probe.cell_of(v)] = Cell::kObstacle;
  }
}

// ---------------------------------------------------------------- warehouse

Draft draw_warehouse(int W, int H, uint64_t seed) {
  Rng rng(seed);
  WarehouseSpec s;
  s.width = W;
  s.height = H;
  s.aisle_width = uniform_int(rng, 1, 2);
  s.cross_aisle_width = uniform_int(rng, 1, 2);
  s.shelf_depth = uniform_int(rng, 1, 2);
  s.shelf_length = uniform_int(rng, 2, 10);
  s.border_width = uniform_int(rng, 1, 2);
  s.station_spacing = uniform_int(rng, 2, 6);
  s.shelf_gap_prob = rng.uniform() < 0.5 ? 0.0 : uniform_2dp(rng, 0.0, 0.15);
  s.pillars = rng.uniform() < 0.3 ? uniform_int(rng, 1, 1 + W * H / 256) : 0;
  s.seed = rng.next();
  const bool storage = std::min(W, H) >= 20 && rng.uniform() < 0.3;
  const int storage_side = uniform_int(rng, 0, 3);  // top, bottom, left, right
  const uint64_t storage_draw = rng.next();
  // Shrink what does not fit rather than fail: a floor of 8 leaves >= 4 cells.
  const int b = s.border_width;
  s.shelf_length = std::min(s.shelf_length, W - 2 * b);
  s.shelf_depth = std::min(s.shelf_depth, H - 2 * b);

  GridMap base = [&] {
    try {
      return generate_warehouse(s);
    } catch (const std::invalid_argument&) {  // too many pillars for the aisles
      s.pillars = 0;
      return generate_warehouse(s);
    }
  }();
  Draft d;
  d.cells.resize(static_cast<size_t>(W) * H);
  for (int y = 0; y < H; ++y)
    for (int x = 0; x < W; ++x) d.cells[y * W + x] = base.cell(x, y);

  d.name = "warehouse " + size_text(W, H) + " aisle " + std::to_string(s.aisle_width) + " cross " +
           std::to_string(s.cross_aisle_width) + " shelf " + std::to_string(s.shelf_depth) + "x" +
           std::to_string(s.shelf_length) + " border " + std::to_string(b) + " stations " +
           std::to_string(s.station_spacing) + " gaps " + fixed2(s.shelf_gap_prob) + " pillars " +
           std::to_string(s.pillars);
  if (storage) {
    // A solid block along one side inside the border corridor, a quarter of
    // the rack depth at most; stations sit on the border and stay.
    Rng block_rng(storage_draw);
    const bool horizontal = storage_side < 2;
    const int extent = (horizontal ? H : W) - 2 * b;
    const int depth = uniform_int(block_rng, 2, std::max(2, extent / 4));
    const int lo = storage_side % 2 == 0 ? b : (horizontal ? H : W) - b - depth;
    for (int i = lo; i < lo + depth; ++i) {
      for (int j = b; j < (horizontal ? W : H) - b; ++j) {
        d.cells[horizontal ? i * W + j : j * W + i] = Cell::kObstacle;
      }
    }
    static const char* const kSides[] = {"top", "bottom", "left", "right"};
    d.name += std::string(" storage ") + kSides[storage_side] + " " + std::to_string(depth);
  }
  return d;
}

// ---------------------------------------------------------------- random

Draft draw_random(int W, int H, uint64_t seed) {
  Rng rng(seed);
  const double density = uniform_2dp(rng, 0.05, 0.30);
  Draft d;
  d.cells.resize(static_cast<size_t>(W) * H);
  for (Cell& c : d.cells) c = rng.uniform() < density ? Cell::kObstacle : Cell::kFree;
  d.name = "random " + size_text(W, H) + " density " + fixed2(density);
  return d;
}

// ---------------------------------------------------------------- rooms

// Splits `extent` cells into rooms of 3..9 interior cells with a 1-cell wall
// between neighbours; the room count follows a per-floor target size. At
// least two rooms (extent >= 8 allows them), so no floor is one open room.
std::vector<int> room_sizes(int extent, int target, Rng& rng) {
  const int fewest = std::max(2, (extent + 1 + 9) / 10), most = (extent + 1) / 4;
  const int n = std::clamp((extent + 1 + (target + 1) / 2) / (target + 1), fewest, most);
  std::vector<int> sizes(static_cast<size_t>(n), 3);
  for (int extra = extent - (n - 1) - 3 * n; extra > 0;) {
    int& s = sizes[rng.below(static_cast<uint32_t>(n))];
    if (s < 9) {
      ++s;
      --extra;
    }
  }
  return sizes;
}

Draft draw_rooms(int W, int H, uint64_t seed) {
  Rng rng(seed);
  const int target = uniform_int(rng, 3, 9);
  const double extra_doors = uniform_2dp(rng, 0.2, 0.8);
  const std::vector<int> rw = room_sizes(W, target, rng), rh = room_sizes(H, target, rng);
  const int nx = static_cast<int>(rw.size()), ny = static_cast<int>(rh.size());
  std::vector<int> rx(nx), ry(ny);  // first interior column / row of each room
  for (int i = 1; i < nx; ++i) rx[i] = rx[i - 1] + rw[i - 1] + 1;
  for (int j = 1; j < ny; ++j) ry[j] = ry[j - 1] + rh[j - 1] + 1;

  Draft d;
  d.cells.assign(static_cast<size_t>(W) * H, Cell::kFree);
  for (int i = 1; i < nx; ++i)
    for (int y = 0; y < H; ++y) d.cells[y * W + rx[i] - 1] = Cell::kObstacle;
  for (int j = 1; j < ny; ++j)
    for (int x = 0; x < W; ++x) d.cells[(ry[j] - 1) * W + x] = Cell::kObstacle;

  // Walls between neighbouring rooms; a random spanning tree (Kruskal) gets
  // doors so every room connects, each other wall with chance extra_doors.
  struct Wall {
    int a, b;
    bool vertical;  // the wall is a column segment (rooms side by side)
  };
  std::vector<Wall> walls;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      if (i + 1 < nx) walls.push_back({j * nx + i, j * nx + i + 1, true});
      if (j + 1 < ny) walls.push_back({j * nx + i, (j + 1) * nx + i, false});
    }
  }
  shuffle(walls, rng);
  std::vector<int> parent(static_cast<size_t>(nx) * ny);
  for (size_t k = 0; k < parent.size(); ++k) parent[k] = static_cast<int>(k);
  auto root = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const Wall& wall : walls) {
    const int ra = root(wall.a), rb = root(wall.b);
    const bool tree = ra != rb;
    if (tree) parent[ra] = rb;
    if (!tree && !(rng.uniform() < extra_doors)) continue;
    const int i = wall.a % nx, j = wall.a / nx;
    const int len = wall.vertical ? rh[j] : rw[i];
    for (int door = uniform_int(rng, 1, 2); door > 0; --door) {
      const int width = uniform_int(rng, 1, 2);
      const int at = uniform_int(rng, 0, len - width);
      for (int k = at; k < at + width; ++k) {
        const int x = wall.vertical ? rx[i + 1] - 1 : rx[i] + k;
        const int y = wall.vertical ? ry[j] + k : ry[j + 1] - 1;
        d.cells[y * W + x] = Cell::kFree;
      }
    }
  }
  const auto [wlo, whi] = std::minmax_element(rw.begin(), rw.end());
  const auto [hlo, hhi] = std::minmax_element(rh.begin(), rh.end());
  d.name = "rooms " + size_text(W, H) + " grid " + size_text(nx, ny) + " interior " +
           std::to_string(std::min(*wlo, *hlo)) + ".." + std::to_string(std::max(*whi, *hhi)) +
           " doors " + fixed2(extra_doors);
  return d;
}

// ---------------------------------------------------------------- maze

Draft draw_maze(int W, int H, uint64_t seed) {
  Rng rng(seed);
  const int corridor = uniform_int(rng, 1, 2);
  const double loops = uniform_2dp(rng, 0.0, 0.2);
  const int pitch = corridor + 1;  // corridor plus a 1-cell wall; the map edge closes the last
  const int nx = (W + 1) / pitch, ny = (H + 1) / pitch;
  Draft d;
  d.cells.assign(static_cast<size_t>(W) * H, Cell::kObstacle);
  auto open = [&](int x0, int y0, int w, int h) {
    for (int y = y0; y < y0 + h; ++y)
      for (int x = x0; x < x0 + w; ++x) d.cells[y * W + x] = Cell::kFree;
  };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) open(i * pitch, j * pitch, corridor, corridor);
  // Wall k of cell c: k 0 east, 1 south. Opening it joins c to that neighbour.
  std::vector<uint8_t> closed(static_cast<size_t>(nx) * ny * 2, 1);
  auto remove_wall = [&](int c, int k) {
    closed[c * 2 + k] = 0;
    const int i = c % nx, j = c / nx;
    if (k == 0) open(i * pitch + corridor, j * pitch, 1, corridor);
    if (k == 1) open(i * pitch, j * pitch + corridor, corridor, 1);
  };
  // Recursive backtracker on an explicit stack.
  std::vector<uint8_t> visited(static_cast<size_t>(nx) * ny, 0);
  std::vector<int> stack = {static_cast<int>(rng.below(static_cast<uint32_t>(nx * ny)))};
  visited[stack[0]] = 1;
  while (!stack.empty()) {
    const int c = stack.back(), i = c % nx, j = c / nx;
    int next[4], wall_cell[4], wall_kind[4], n = 0;
    auto consider = [&](bool ok, int to, int cell, int kind) {
      if (!ok || visited[to]) return;
      next[n] = to, wall_cell[n] = cell, wall_kind[n] = kind, ++n;
    };
    consider(i + 1 < nx, c + 1, c, 0);
    consider(i > 0, c - 1, c - 1, 0);
    consider(j + 1 < ny, c + nx, c, 1);
    consider(j > 0, c - nx, c - nx, 1);
    if (n == 0) {
      stack.pop_back();
      continue;
    }
    const int pick = static_cast<int>(rng.below(static_cast<uint32_t>(n)));
    remove_wall(wall_cell[pick], wall_kind[pick]);
    visited[next[pick]] = 1;
    stack.push_back(next[pick]);
  }
  // Loops: open a fraction of the interior walls still standing.
  std::vector<std::pair<int, int>> standing;
  for (int c = 0; c < nx * ny; ++c) {
    if (c % nx + 1 < nx && closed[c * 2]) standing.push_back({c, 0});
    if (c / nx + 1 < ny && closed[c * 2 + 1]) standing.push_back({c, 1});
  }
  shuffle(standing, rng);
  const size_t remove =
      static_cast<size_t>(std::lround(loops * static_cast<double>(standing.size())));
  for (size_t k = 0; k < remove; ++k) remove_wall(standing[k].first, standing[k].second);
  d.name = "maze " + size_text(W, H) + " corridor " + std::to_string(corridor) + " loops " +
           fixed2(loops);
  return d;
}

void check_size(const char* what, int v) {
  if (v < kMinFloorSize || v > kMaxFloorSize) {
    throw std::invalid_argument(std::string("floor ") + what + " " + std::to_string(v) +
                                " is outside " + std::to_string(kMinFloorSize) + ".." +
                                std::to_string(kMaxFloorSize));
  }
}

}  // namespace

const char* floor_family_name(FloorFamily f) {
  switch (f) {
    case FloorFamily::kWarehouse:
      return "warehouse";
    case FloorFamily::kRandom:
      return "random";
    case FloorFamily::kRooms:
      return "rooms";
    case FloorFamily::kMaze:
      return "maze";
  }
  return "invalid";
}

GridMap generate_floor(FloorFamily family, int width, int height, uint64_t seed) {
  check_size("width", width);
  check_size("height", height);
  Draft (*draw)(int, int, uint64_t) = nullptr;
  switch (family) {
    case FloorFamily::kWarehouse:
      draw = draw_warehouse;
      break;
    case FloorFamily::kRandom:
      draw = draw_random;
      break;
    case FloorFamily::kRooms:
      draw = draw_rooms;
      break;
    case FloorFamily::kMaze:
      draw = draw_maze;
      break;
  }
  if (draw == nullptr) {
    throw std::invalid_argument("floor family " + std::to_string(static_cast<int>(family)) +
                                " is not one of warehouse, random, rooms, maze");
  }
  // Redraw (rarely: a random floor split by its obstacles) until a quarter
  // of the cells are free.
  const std::string suffix = " seed " + std::to_string(seed);
  for (int attempt = 0; attempt < 16; ++attempt) {
    Draft d = draw(width, height, attempt == 0 ? seed : derive_seed(seed, attempt));
    keep_largest(width, height, d.cells);
    const size_t free = static_cast<size_t>(
        std::count_if(d.cells.begin(), d.cells.end(), [](Cell c) { return c != Cell::kObstacle; }));
    if (4 * free < d.cells.size()) continue;
    d.name += suffix;
    if (attempt > 0) d.name += " attempt " + std::to_string(attempt);
    return GridMap(width, height, std::move(d.cells), std::move(d.name));
  }
  // Not reached in practice; an open floor keeps the promise.
  return GridMap(width, height, std::vector<Cell>(static_cast<size_t>(width) * height, Cell::kFree),
                 std::string(floor_family_name(family)) + " " + size_text(width, height) +
                     " open fallback" + suffix);
}

FloorSampler::FloorSampler(const std::array<double, kNumFloorFamilies>& weights, int min_size,
                           int max_size)
    : weights_(weights), min_size_(min_size), max_size_(max_size) {
  for (int f = 0; f < kNumFloorFamilies; ++f) {
    const double w = weights[f];
    if (!std::isfinite(w) || w < 0) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g", w);
      throw std::invalid_argument(std::string("floor family weight ") + buf + " of " +
                                  floor_family_name(static_cast<FloorFamily>(f)) +
                                  " must be finite and >= 0");
    }
    total_ += w;
  }
  if (!(total_ > 0)) throw std::invalid_argument("floor family weights are all 0");
  check_size("min_size", min_size);
  check_size("max_size", max_size);
  if (min_size > max_size) {
    throw std::invalid_argument("floor min_size " + std::to_string(min_size) +
                                " is above max_size " + std::to_string(max_size));
  }
}

GridMap FloorSampler::draw(uint64_t seed) const {
  Rng rng(derive_seed(seed, 0));
  double r = rng.uniform() * total_;
  int family = -1;
  for (int f = 0; f < kNumFloorFamilies; ++f) {
    if (!(weights_[f] > 0)) continue;
    family = f;  // the last positive weight also catches rounding at the top
    if (r < weights_[f]) break;
    r -= weights_[f];
  }
  const int width = uniform_int(rng, min_size_, max_size_);
  const int height = uniform_int(rng, min_size_, max_size_);
  return generate_floor(static_cast<FloorFamily>(family), width, height, derive_seed(seed, 1));
}

GridMap sample_floor(const std::array<double, kNumFloorFamilies>& weights, int min_size,
                     int max_size, uint64_t seed) {
  return FloorSampler(weights, min_size, max_size).draw(seed);
}

}  // namespace gp
