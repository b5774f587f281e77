#pragma once
// The map as the browser viewer draws it: the 2D slice as a PNG and the occupied voxels as a flat
// float32 array (GET /slice.png, GET /voxels.bin and the data embedded in PREFIX.html).

#include <cstddef>
#include <string>

#include "octo_server/map/radar_map.hpp"
#include "octo_server/map/slice.hpp"

namespace omni {

// An 8-bit greyscale PNG with the pixels of the slice PGM (octo_server/export/exports.hpp: image
// row 0 = highest y; occupied 0, free 254, unknown 205). An empty grid is one unknown pixel.
// Throws std::runtime_error when libpng fails.
std::string slice_png_bytes(const SliceGrid& grid);

// Floats per voxel in voxel_bytes(): x_m, y_m, z_m (voxel centre, world frame), intensity.
inline constexpr std::size_t kVoxelFloats = 4;

// The centres of all occupied max-depth voxels (pruned leaves expanded, as in the .pcd) with the
// map's mean echo intensity, kVoxelFloats little-endian float32 per voxel, in leaf order.
std::string voxel_bytes(const RadarMap& map);

}  // namespace omni
