#include "cone_projection/side_choice.hpp"

#include <algorithm>
#include <cmath>

namespace omni {

PathSide choose_side(const Detection& detection, double min_separation_deg) {
  if (!detection.doa_theta_rad) return PathSide::Unknown;
  const Vec3 v(detection.v_dir_world.x(), detection.v_dir_world.y(), 0.0);
  const double theta = *detection.doa_theta_rad;
  const Vec3 b3 = detection.q_world_radar * Vec3(std::cos(theta), std::sin(theta), 0.0);
  const Vec3 b(b3.x(), b3.y(), 0.0);
  if (v.norm() < 1e-9 || b.norm() < 1e-9) return PathSide::Unknown;
  const Vec3 v_hat = v.normalized(), b_hat = b.normalized();
  const double alpha = std::acos(std::clamp(detection.ratio, -1.0, 1.0));
  const Vec3 left_normal = Vec3::UnitZ().cross(v_hat);
  auto angle_to_bearing = [&](double sign) {
    const Vec3 u = std::cos(alpha) * v_hat + sign * std::sin(alpha) * left_normal;
    return std::acos(std::clamp(u.dot(b_hat), -1.0, 1.0));
  };
  const double to_left = angle_to_bearing(1.0), to_right = angle_to_bearing(-1.0);
  if (std::abs(to_left - to_right) < min_separation_deg * M_PI / 180.0) return PathSide::Unknown;
  return to_left < to_right ? PathSide::Left : PathSide::Right;
}

}  // namespace omni
