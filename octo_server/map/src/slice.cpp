#include "octo_server/map/slice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace omni {

namespace {

constexpr long kMaxCells = 100'000'000;

// Max-depth voxel keys x0.., y0.., z0.. (n per axis) covered by one leaf.
struct Footprint {
  long x0, y0, z0, n;
};

Footprint footprint(const octomap::OcTree::leaf_iterator& it, unsigned tree_depth) {
  const octomap::OcTreeKey k = it.getIndexKey();
  return {k[0], k[1], k[2], 1L << (tree_depth - it.getDepth())};
}

// Smallest key along one axis whose voxel centre is >= z (clamped to the key range).
long first_key_at_or_above(const octomap::OcTree& tree, double z) {
  constexpr long kMaxKey = std::numeric_limits<octomap::key_type>::max();
  const double guess = std::floor(z / tree.getResolution()) + tree.coordToKey(0.0);
  long k = static_cast<long>(std::clamp(guess, 0.0, static_cast<double>(kMaxKey)));
  while (k > 0 && tree.keyToCoord(static_cast<octomap::key_type>(k - 1)) >= z) --k;
  while (k <= kMaxKey && tree.keyToCoord(static_cast<octomap::key_type>(k)) < z) ++k;
  return k;
}

}  // namespace

int8_t SliceGrid::at(int ix, int iy) const {
  if (ix < 0 || iy < 0 || ix >= width || iy >= height) return kUnknown;
  return cells[static_cast<std::size_t>(iy) * static_cast<std::size_t>(width) + static_cast<std::size_t>(ix)];
}

Vec2 SliceGrid::center(int ix, int iy) const {
  return {origin_x_m + (ix + 0.5) * resolution_m, origin_y_m + (iy + 0.5) * resolution_m};
}

SliceGrid make_slice(const octomap::OcTree& tree, double z_min_m, double z_max_m) {
  if (!(z_min_m <= z_max_m)) {
    throw std::invalid_argument("slice z band is empty: z_min_m must not exceed z_max_m");
  }
  SliceGrid grid;
  grid.resolution_m = tree.getResolution();
  const unsigned depth = tree.getTreeDepth();

  long x_lo = std::numeric_limits<long>::max(), y_lo = x_lo;
  long x_hi = std::numeric_limits<long>::min(), y_hi = x_hi;
  for (auto it = tree.begin_leafs(static_cast<unsigned char>(depth)); it != tree.end_leafs(); ++it) {
    const Footprint f = footprint(it, depth);
    x_lo = std::min(x_lo, f.x0);
    y_lo = std::min(y_lo, f.y0);
    x_hi = std::max(x_hi, f.x0 + f.n - 1);
    y_hi = std::max(y_hi, f.y0 + f.n - 1);
  }
  if (x_lo > x_hi) return grid;

  const long width = x_hi - x_lo + 1, height = y_hi - y_lo + 1;
  if (width * height > kMaxCells) {
    throw std::invalid_argument("slice of " + std::to_string(width) + " x " + std::to_string(height) +
                                " cells is too large");
  }
  grid.width = static_cast<int>(width);
  grid.height = static_cast<int>(height);
  grid.origin_x_m = tree.keyToCoord(static_cast<octomap::key_type>(x_lo)) - 0.5 * grid.resolution_m;
  grid.origin_y_m = tree.keyToCoord(static_cast<octomap::key_type>(y_lo)) - 0.5 * grid.resolution_m;
  grid.cells.assign(static_cast<std::size_t>(width * height), SliceGrid::kUnknown);

  const long z_lo = first_key_at_or_above(tree, z_min_m);
  const long z_hi = first_key_at_or_above(tree, std::nextafter(z_max_m, HUGE_VAL)) - 1;
  for (auto it = tree.begin_leafs(static_cast<unsigned char>(depth)); it != tree.end_leafs(); ++it) {
    const Footprint f = footprint(it, depth);
    if (f.z0 > z_hi || f.z0 + f.n - 1 < z_lo) continue;
    const bool occupied = tree.isNodeOccupied(*it);
    for (long y = f.y0; y < f.y0 + f.n; ++y) {
      for (long x = f.x0; x < f.x0 + f.n; ++x) {
        int8_t& cell = grid.cells[static_cast<std::size_t>((y - y_lo) * width + (x - x_lo))];
        if (occupied) {
          cell = SliceGrid::kOccupied;
        } else if (cell == SliceGrid::kUnknown) {
          cell = SliceGrid::kFree;
        }
      }
    }
  }
  return grid;
}

}  // namespace omni
