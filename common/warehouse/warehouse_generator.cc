#include "warehouse/warehouse_generator.h"

#include <stdexcept>
#include <vector>

#include "util/rng.h"

namespace gp {
namespace {

// Splits `extent` cells into `count` blocks of `block` cells separated by
// `gap` cells, centred. Returns the offset of the first block, or -1 when not
// even one block fits.
int fit_blocks(int extent, int block, int gap, int& count) {
  count = (extent + gap) / (block + gap);
  if (count <= 0) return -1;
  const int used = count * block + (count - 1) * gap;
  return (extent - used) / 2;
}

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("warehouse generator: " + what);
}

// Keeps only the largest 4-connected region of non-obstacle cells.
void drop_unreachable(int width, int height, std::vector<Cell>& cells) {
  const GridMap probe(width, height, cells, "probe");
  if (probe.num_components() <= 1) return;
  for (int v = 0; v < probe.num_nodes(); ++v) {
    if (probe.component_of(v) != probe.largest_component())
      cells[probe.cell_of(v)] = Cell::kObstacle;
  }
}

}  // namespace

std::string WarehouseSpec::describe() const {
  std::string s = "warehouse " + std::to_string(width) + "x" + std::to_string(height) + " aisle " +
                  std::to_string(aisle_width) + " cross " + std::to_string(cross_aisle_width) +
                  " shelf " + std::to_string(shelf_depth) + "x" + std::to_string(shelf_length) +
                  " border " + std::to_string(border_width);
  if (shelf_gap_prob > 0 || pillars > 0) {
    s += " gaps " + std::to_string(shelf_gap_prob) + " pillars " + std::to_string(pillars) +
         " seed " + std::to_string(seed);
  }
  return s;
}

GridMap generate_warehouse(const WarehouseSpec& spec) {
  require(spec.width >= 8 && spec.width <= 4096, "width must be in 8..4096");
  require(spec.height >= 8 && spec.height <= 4096, "height must be in 8..4096");
  require(spec.aisle_width >= 1, "aisle_width must be >= 1");
  require(spec.cross_aisle_width >= 1, "cross_aisle_width must be >= 1");
  require(spec.shelf_depth >= 1, "shelf_depth must be >= 1");
  require(spec.shelf_length >= 1, "shelf_length must be >= 1");
  require(spec.border_width >= 1, "border_width must be >= 1");
  require(spec.station_spacing >= 1, "station_spacing must be >= 1");
  require(spec.shelf_gap_prob >= 0.0 && spec.shelf_gap_prob < 1.0,
          "shelf_gap_prob must be in [0, 1)");
  require(spec.pillars >= 0, "pillars must be >= 0");

  const int W = spec.width, H = spec.height, b = spec.border_width;
  int blocks_x = 0, blocks_y = 0;
  const int x0 = fit_blocks(W - 2 * b, spec.shelf_length, spec.cross_aisle_width, blocks_x);
  const int y0 = fit_blocks(H - 2 * b, spec.shelf_depth, spec.aisle_width, blocks_y);
  require(x0 >= 0, "floor width " + std::to_string(W) + " leaves no room for a shelf of length " +
                       std::to_string(spec.shelf_length) + " inside a border of " +
                       std::to_string(b));
  require(y0 >= 0, "floor height " + std::to_string(H) + " leaves no room for a shelf of depth " +
                       std::to_string(spec.shelf_depth) + " inside a border of " +
                       std::to_string(b));

  Rng rng(spec.seed);
  std::vector<Cell> cells(static_cast<size_t>(W) * H, Cell::kFree);
  for (int by = 0; by < blocks_y; ++by) {
    const int top = b + y0 + by * (spec.shelf_depth + spec.aisle_width);
    for (int bx = 0; bx < blocks_x; ++bx) {
      const int left = b + x0 + bx * (spec.shelf_length + spec.cross_aisle_width);
      for (int y = top; y < top + spec.shelf_depth; ++y) {
        for (int x = left; x < left + spec.shelf_length; ++x) {
          const bool gap = spec.shelf_gap_prob > 0 && rng.uniform() < spec.shelf_gap_prob;
          cells[y * W + x] = gap ? Cell::kFree : Cell::kObstacle;
        }
      }
    }
  }
  // Stations on the left and right edges, first one centred on the racks.
  for (int y = b + y0 % spec.station_spacing; y < H - b; y += spec.station_spacing) {
    cells[y * W] = Cell::kStation;
    cells[y * W + W - 1] = Cell::kStation;
  }
  // Pillars: free non-station cells off the border corridor, drawn without
  // replacement from the aisle cells.
  if (spec.pillars > 0) {
    std::vector<int> candidates;
    for (int y = b; y < H - b; ++y) {
      for (int x = b; x < W - b; ++x) {
        if (cells[y * W + x] == Cell::kFree) candidates.push_back(y * W + x);
      }
    }
    require(spec.pillars <= static_cast<int>(candidates.size()) / 4,
            "pillars must be at most a quarter of the aisle cells (" +
                std::to_string(candidates.size() / 4) + ")");
    for (int i = 0; i < spec.pillars; ++i) {
      const int j = i + static_cast<int>(rng.below(static_cast<uint32_t>(candidates.size() - i)));
      std::swap(candidates[i], candidates[j]);
      cells[candidates[i]] = Cell::kObstacle;
    }
  }
  drop_unreachable(W, H, cells);
  return GridMap(W, H, std::move(cells), spec.describe());
}

}  // namespace gp
