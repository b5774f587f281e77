#include "cone_projection/bearing_spread.hpp"

#include <algorithm>
#include <cmath>

namespace omni {

std::vector<WeightedPoint> spread_about_bearing(const Detection& d, const Vec2& bearing_xy, double sigma_m, int side,
                                                const ProjectionOptions& options) {
  constexpr double kStep_m = 0.01;
  constexpr int kMaxSamples = 2000;
  std::vector<WeightedPoint> out;
  if (!(options.spread_max_arc_m > 0.0) || !(sigma_m > 0.0) || !(d.range_m > 0.0) || bearing_xy.norm() < 1e-9)
    return out;
  if (6.0 * sigma_m > options.spread_max_arc_m) return out;
  const Vec3 b3 = d.q_world_radar * Vec3::UnitX();
  const Vec2 boresight = Vec2(b3.x(), b3.y());
  if (boresight.norm() < 1e-9) return out;
  const Vec2 v = d.v_dir_world.head<2>();
  if (side != 0 && v.norm() < 1e-9) return out;
  const double fov = options.fov_azimuth_deg * M_PI / 180.0;
  const double centre = std::atan2(bearing_xy.y(), bearing_xy.x());
  const double half = std::min(3.0 * sigma_m / d.range_m, M_PI);
  const int n = std::clamp(static_cast<int>(std::ceil(2.0 * half * d.range_m / kStep_m)) + 1, 3, kMaxSamples);
  double total = 0.0;
  for (int k = 0; k < n; ++k) {
    const double offset = -half + 2.0 * half * static_cast<double>(k) / static_cast<double>(n - 1);
    const Vec2 u(std::cos(centre + offset), std::sin(centre + offset));
    if (std::acos(std::clamp(u.dot(boresight.normalized()), -1.0, 1.0)) > fov) continue;
    if (side != 0 && static_cast<double>(side) * (v.x() * u.y() - v.y() * u.x()) < 0.0) continue;
    const double z = offset * d.range_m / sigma_m;
    const double w = std::exp(-0.5 * z * z);
    out.push_back({Vec3(d.p_world_radar + d.range_m * Vec3(u.x(), u.y(), 0.0)), w});
    total += w;
  }
  if (!(total > 0.0)) {
    out.clear();
    return out;
  }
  for (WeightedPoint& p : out) p.weight /= total;
  return out;
}

void weigh_track_spread(std::vector<WeightedPoint>& points, long& count) {
  const double w = 1.0 / static_cast<double>(++count);
  for (WeightedPoint& p : points) p.weight *= w;
}

}  // namespace omni
