#pragma once
// 2D navigation slice of the OcTree: one cell per voxel column over a z band, aligned with
// OctoMap's voxel grid.

#include <octomap/OcTree.h>

#include <cstdint>
#include <vector>

#include "radar_io/core/types.hpp"

namespace omni {

struct SliceGrid {
  static constexpr int8_t kUnknown = -1;
  static constexpr int8_t kFree = 0;
  static constexpr int8_t kOccupied = 100;

  double resolution_m = 0.0;
  double origin_x_m = 0.0;  // world xy of the lower-left corner of cell (0, 0)
  double origin_y_m = 0.0;
  int width = 0;
  int height = 0;
  std::vector<int8_t> cells;  // index iy * width + ix; row 0 = lowest y

  // Value of cell (ix, iy); kUnknown outside the grid.
  int8_t at(int ix, int iy) const;
  // World xy of the centre of cell (ix, iy) (also for indices outside the grid).
  Vec2 center(int ix, int iy) const;
  bool empty() const { return width <= 0 || height <= 0; }
};

// Slice over the xy bounding box of all leaves (pruned leaves cover their whole footprint); cell
// (ix, iy) is the voxel column of keys (kx_min + ix, ky_min + iy). A cell is kOccupied if an
// occupied voxel with centre z in [z_min_m, z_max_m] covers it, kFree if a known voxel in the band
// covers it and none is occupied, kUnknown otherwise. An empty tree gives a 0x0 grid with the
// tree's resolution. Throws std::invalid_argument if z_min_m > z_max_m or the grid would exceed
// 10^8 cells.
SliceGrid make_slice(const octomap::OcTree& tree, double z_min_m, double z_max_m);

}  // namespace omni
