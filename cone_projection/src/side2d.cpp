#include "cone_projection/side2d.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace omni {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Unit vector of v projected onto the xy plane, or nullopt when v is (nearly) vertical.
std::optional<Vec3> horizontal_unit(const Vec3& v) {
  const Vec3 h(v.x(), v.y(), 0.0);
  const double n = h.norm();
  if (n < 1e-9) return std::nullopt;
  return Vec3(h / n);
}

}  // namespace

int looking_side(const Vec3& v_dir_world, const Eigen::Quaterniond& q_world_radar, double min_side_angle_deg) {
  const auto v = horizontal_unit(v_dir_world);
  const auto b = horizontal_unit(q_world_radar * Vec3::UnitX());
  if (!v || !b) return 0;
  const double sin_angle = v->cross(*b).z();
  if (std::abs(sin_angle) < std::sin(min_side_angle_deg * kDeg)) return 0;
  return sin_angle > 0.0 ? 1 : -1;
}

double cross_range_sigma_m(double range_m, double ratio, double ratio_sigma) {
  const double sin_alpha = std::sqrt(std::max(0.0, 1.0 - ratio * ratio));
  if (ratio_sigma <= 0.0) return 0.0;
  if (sin_alpha <= 0.0) return std::numeric_limits<double>::infinity();
  return range_m * ratio_sigma / sin_alpha;
}

double own_cross_range_sigma_m(const Detection& d) {
  const double along = cross_range_sigma_m(d.range_m, d.ratio, std::hypot(d.ratio_sigma, d.odometry_ratio_sigma));
  return std::hypot(along, d.range_m * d.direction_sigma_rad);
}

Side2dResult project_planar(const Detection& detection, int side, const ProjectionOptions& options) {
  Side2dResult result;
  if (options.max_cross_range_sigma_m > 0.0 && own_cross_range_sigma_m(detection) > options.max_cross_range_sigma_m) {
    result.reject = ProjectionReject::Uncertain;
    return result;
  }
  const auto v = horizontal_unit(detection.v_dir_world);
  const auto boresight = horizontal_unit(detection.q_world_radar * Vec3::UnitX());
  if (!v || !boresight) {
    result.reject = ProjectionReject::NoMotion;
    return result;
  }
  const double alpha = std::acos(std::clamp(detection.ratio, -1.0, 1.0));
  const Vec3 normal = Vec3::UnitZ().cross(*v) * static_cast<double>(side);
  const Vec3 u = std::cos(alpha) * *v + std::sin(alpha) * normal;
  const double off_boresight = std::acos(std::clamp(u.dot(*boresight), -1.0, 1.0));
  if (off_boresight > options.fov_azimuth_deg * kDeg) {
    result.reject = ProjectionReject::OutsideFov;
    return result;
  }
  result.p_world = detection.p_world_radar + detection.range_m * u;
  return result;
}

Side2dResult project_side2d(const Detection& detection, const ProjectionOptions& options) {
  Side2dResult result;
  if (!horizontal_unit(detection.v_dir_world)) {
    result.reject = ProjectionReject::NoMotion;
    return result;
  }
  const int side = looking_side(detection.v_dir_world, detection.q_world_radar, kMinSideAngleDeg);
  if (side == 0) {
    result.reject = ProjectionReject::AmbiguousSide;
    return result;
  }
  return project_planar(detection, side, options);
}

}  // namespace omni
