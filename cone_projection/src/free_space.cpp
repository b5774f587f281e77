// Per-scan miss voxels from a free-space stencil (free_space.hpp).
#include <algorithm>
#include <cmath>

#include "cone_projection/free_space.hpp"

namespace omni {
namespace {

bool azimuth_ok(double az, const SensorWindow& w) {
  return w.full_azimuth() || (az >= w.az_min_rad && az <= w.az_max_rad);
}

}  // namespace

void free_space_candidates(const FreeSpaceStencil& stencil, const Iso3& T_world_radar,
                           const std::vector<bool>& occupied, const std::optional<Vec3>& keep_side_normal_world,
                           std::vector<VoxelKey>& keys) {
  keys.clear();
  const Vec3 p = T_world_radar.translation();
  // Stencil frame -> world: the radar itself (Shell3d) or its boresight's heading (Arc2d).
  Eigen::Matrix3d R_world_stencil = T_world_radar.linear();
  if (stencil.shape == FreeSpaceShape::Arc2d) {
    const Vec3 b = T_world_radar.linear() * Vec3::UnitX();
    if (std::hypot(b.x(), b.y()) < 1e-9) return;
    R_world_stencil = Eigen::AngleAxisd(std::atan2(b.y(), b.x()), Vec3::UnitZ()).toRotationMatrix();
  }
  const Eigen::Matrix3d R_stencil_world = R_world_stencil.transpose();
  const double res = stencil.resolution_m;
  const int last_bin = std::min(stencil.n_bins, static_cast<int>(occupied.size()));

  for (int k = stencil.first_bin; k < last_bin; ++k) {
    if (occupied[static_cast<std::size_t>(k)]) continue;
    const double r = stencil.range_m(k);
    const double r_max = r + 0.5 * res;
    const std::size_t i0 = stencil.bin_begin[static_cast<std::size_t>(k - stencil.first_bin)];
    const std::size_t i1 = stencil.bin_begin[static_cast<std::size_t>(k - stencil.first_bin + 1)];
    VoxelKey last{};
    bool have_last = false;
    for (std::size_t i = i0; i < i1; ++i) {
      const Vec3 q = p + r * (R_world_stencil * stencil.directions[i].cast<double>());
      const VoxelKey key = voxel_key(q, res);
      if (have_last && key == last) continue;  // consecutive samples often share a voxel
      last = key;
      have_last = true;
      const Vec3 delta = voxel_centre(key, res) - p;
      if (keep_side_normal_world && delta.dot(*keep_side_normal_world) < 0.0) continue;
      const Vec3 local = R_stencil_world * delta;
      if (stencil.shape == FreeSpaceShape::Arc2d) {
        const double horizontal = local.head<2>().norm();
        if (horizontal > r_max || horizontal == 0.0) continue;
        if (!azimuth_ok(std::atan2(local.y(), local.x()), stencil.window)) continue;
      } else {
        if (local.norm() > r_max || !in_window(local, stencil.window)) continue;
      }
      keys.push_back(key);
    }
  }
}

std::vector<WeightedVoxel> free_space_misses(const FreeSpaceStencil& stencil, const Iso3& T_world_radar,
                                             const std::vector<bool>& occupied, double weight,
                                             const std::optional<Vec3>& keep_side_normal_world) {
  std::vector<VoxelKey> keys;
  free_space_candidates(stencil, T_world_radar, occupied, keep_side_normal_world, keys);
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<WeightedVoxel> out;
  out.reserve(keys.size());
  for (const VoxelKey& key : keys) out.push_back({key, weight});
  return out;
}

}  // namespace omni
