#include "cone_projection/side_choice.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

namespace omni {

namespace {

struct Candidates {
  double to_left = 0.0, to_right = 0.0;  // angles from each mirror candidate to the DOA bearing
};

std::optional<Candidates> candidate_angles(const Detection& detection) {
  if (!detection.doa_theta_rad) return std::nullopt;
  const Vec3 v(detection.v_dir_world.x(), detection.v_dir_world.y(), 0.0);
  const double theta = *detection.doa_theta_rad;
  const Vec3 b3 = detection.q_world_radar * Vec3(std::cos(theta), std::sin(theta), 0.0);
  const Vec3 b(b3.x(), b3.y(), 0.0);
  if (v.norm() < 1e-9 || b.norm() < 1e-9) return std::nullopt;
  const Vec3 v_hat = v.normalized(), b_hat = b.normalized();
  const double alpha = std::acos(std::clamp(detection.ratio, -1.0, 1.0));
  const Vec3 left_normal = Vec3::UnitZ().cross(v_hat);
  auto angle_to_bearing = [&](double sign) {
    const Vec3 u = std::cos(alpha) * v_hat + sign * std::sin(alpha) * left_normal;
    return std::acos(std::clamp(u.dot(b_hat), -1.0, 1.0));
  };
  return Candidates{angle_to_bearing(1.0), angle_to_bearing(-1.0)};
}

}  // namespace

PathSide choose_side(const Detection& detection, double min_separation_deg) {
  const std::optional<Candidates> c = candidate_angles(detection);
  if (!c) return PathSide::Unknown;
  if (std::abs(c->to_left - c->to_right) < min_separation_deg * M_PI / 180.0) return PathSide::Unknown;
  return c->to_left < c->to_right ? PathSide::Left : PathSide::Right;
}

std::optional<double> doa_mismatch_rad(const Detection& detection, PathSide side) {
  if (side == PathSide::Unknown) return std::nullopt;
  const std::optional<Candidates> c = candidate_angles(detection);
  if (!c) return std::nullopt;
  return side == PathSide::Left ? c->to_left : c->to_right;
}

}  // namespace omni
