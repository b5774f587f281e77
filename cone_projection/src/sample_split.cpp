#include "cone_projection/sample_split.hpp"

#include <cmath>

namespace omni {

std::array<WeightedPoint, 4> split_sample_xy(const Vec3& p_world, double resolution_m) {
  // Continuous index in units of voxels, relative to the centre grid.
  const double fx = p_world.x() / resolution_m - 0.5;
  const double fy = p_world.y() / resolution_m - 0.5;
  const double ix = std::floor(fx), iy = std::floor(fy);
  const double tx = fx - ix, ty = fy - iy;  // distance fraction from the lower centre
  std::array<WeightedPoint, 4> out;
  int n = 0;
  for (int dy = 0; dy < 2; ++dy) {
    for (int dx = 0; dx < 2; ++dx) {
      const double wx = dx ? tx : 1.0 - tx;
      const double wy = dy ? ty : 1.0 - ty;
      out[static_cast<std::size_t>(n++)] = {
          Vec3((ix + dx + 0.5) * resolution_m, (iy + dy + 0.5) * resolution_m, p_world.z()), wx * wy};
    }
  }
  return out;
}

}  // namespace omni
