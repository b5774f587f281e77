#pragma once
// Planar poses and velocities of base_footprint in the world (map) frame, REP 103 axes.

#include <cmath>

#include "radar_io/core/types.hpp"

namespace omni {

struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;  // counter-clockwise from world +x
};

// Time derivative of a Pose2: world-frame linear velocity and yaw rate, plus the vertical speed
// of a 3D (drone) trajectory, 0 for ground robots.
struct Twist2 {
  double vx_mps = 0.0;
  double vy_mps = 0.0;
  double yaw_rate_rps = 0.0;
  double vz_mps = 0.0;
};

// Angle wrapped into (-pi, pi].
inline double wrap_angle_rad(double a_rad) {
  const double w = std::remainder(a_rad, 2.0 * M_PI);
  return w <= -M_PI ? w + 2.0 * M_PI : w;
}

// a * b: the pose b, given in a's frame, expressed in a's parent frame.
inline Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  return {a.x_m + c * b.x_m - s * b.y_m, a.y_m + s * b.x_m + c * b.y_m, wrap_angle_rad(a.yaw_rad + b.yaw_rad)};
}

// a^-1 * b: the pose b expressed in a's frame.
inline Pose2 between(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  const double dx = b.x_m - a.x_m, dy = b.y_m - a.y_m;
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle_rad(b.yaw_rad - a.yaw_rad)};
}

// The planar pose as a 3D isometry (z = 0, rotation about +z): T_world_base.
inline Iso3 to_iso3(const Pose2& p) {
  Iso3 T = Iso3::Identity();
  T.translation() = Vec3(p.x_m, p.y_m, 0.0);
  T.linear() = Eigen::AngleAxisd(p.yaw_rad, Vec3::UnitZ()).toRotationMatrix();
  return T;
}

// The planar pose lifted to height z_m (world z): the T_world_base of a level 3D body.
inline Iso3 to_iso3(const Pose2& p, double z_m) {
  Iso3 T = to_iso3(p);
  T.translation().z() = z_m;
  return T;
}

}  // namespace omni
