#pragma once
// Side-looking 2D reprojection (thesis 3.2): a detection at range R with v_D / v_R = cos(alpha)
// lies at angle alpha from the radar's own velocity, on the side the radar looks to.

#include <optional>

#include "cone_projection/options.hpp"
#include "doppler/range_line.hpp"

namespace omni {

// A boresight closer than this to the velocity line looks to neither side: side2d does not map
// its detections, and free space does not clear its bins.
inline constexpr double kMinSideAngleDeg = 10.0;

enum class ProjectionReject {
  None,
  NoMotion,
  AmbiguousSide,
  OutsideFov,
  Uncertain,  // the cross-range standard error exceeds ProjectionOptions::max_cross_range_sigma_m
};

// Cross-range standard error (m) of a planar or ring point: an error s in v_D / v_R = cos(alpha)
// moves the point by R s / sin(alpha) across the line of sight. Infinite at alpha = 0 or 180 deg.
double cross_range_sigma_m(double range_m, double ratio, double ratio_sigma);

// The cross-range standard error of a detection placed at its own Doppler angle, the odometry's
// part included: R sqrt((sigma_fit^2 + sigma_odometry^2) / sin^2(alpha) + sigma_direction^2)
// (Detection::ratio_sigma, odometry_ratio_sigma, direction_sigma_rad). Infinite at alpha = 0.
double own_cross_range_sigma_m(const Detection& detection);

struct Side2dResult {
  std::optional<Vec3> p_world;  // mapped point (at the radar's height)
  ProjectionReject reject = ProjectionReject::None;
};

// Side of the path the radar looks to: +1 left of its velocity, -1 right, 0 when the boresight
// lies within `min_side_angle_deg` of the velocity line (forward or backward looking).
// side2d and free space use kMinSideAngleDeg.
int looking_side(const Vec3& v_dir_world, const Eigen::Quaterniond& q_world_radar, double min_side_angle_deg);

// Maps one detection in the horizontal plane of the radar at +alpha from the radar's horizontal
// velocity (side = +1, left of the path) or -alpha (side = -1, right). Points outside the
// azimuth field of view (fov_azimuth_deg about the boresight) are rejected.
Side2dResult project_planar(const Detection& detection, int side, const ProjectionOptions& options);

// Maps one detection in the horizontal plane of the radar. alpha = acos(ratio) is measured from
// the radar's velocity projected onto the ground plane. Points outside the azimuth field of
// view (fov_azimuth_deg about the boresight) are rejected.
Side2dResult project_side2d(const Detection& detection, const ProjectionOptions& options);

}  // namespace omni
