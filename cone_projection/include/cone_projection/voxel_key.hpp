#pragma once
// Integer voxel indices in OctoMap's grid convention: index = floor(coord / resolution), voxel
// centre at (index + 0.5) * resolution. (OctoMap's OcTreeKey is this index + 2^15 per axis at
// the tree's maximum depth.)

#include <cmath>
#include <compare>
#include <cstdint>

#include "radar_io/core/types.hpp"

namespace omni {

struct VoxelKey {
  std::int32_t x = 0, y = 0, z = 0;
  auto operator<=>(const VoxelKey&) const = default;
};

// One voxel and the share of one observation's evidence it receives.
struct WeightedVoxel {
  VoxelKey key;
  double weight = 0.0;
};

// Index of the voxel holding p_world.
inline VoxelKey voxel_key(const Vec3& p_world, double resolution_m) {
  return {static_cast<std::int32_t>(std::floor(p_world.x() / resolution_m)),
          static_cast<std::int32_t>(std::floor(p_world.y() / resolution_m)),
          static_cast<std::int32_t>(std::floor(p_world.z() / resolution_m))};
}

// Centre of voxel `key` in the world.
inline Vec3 voxel_centre(const VoxelKey& key, double resolution_m) {
  return Vec3((key.x + 0.5) * resolution_m, (key.y + 0.5) * resolution_m, (key.z + 0.5) * resolution_m);
}

}  // namespace omni
