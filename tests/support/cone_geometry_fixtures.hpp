#pragma once
// Shared helpers of the cone_projection geometry tests: noise-free detections of known targets.

#include <algorithm>
#include <cmath>
#include <vector>

#include "cone_projection/track_fusion.hpp"
#include "doppler/range_line.hpp"
#include "radar_io/core/mount.hpp"

namespace omni::testing_geo {

constexpr double kDeg = M_PI / 180.0;

// The rotation of a mount given as yaw/pitch/roll degrees (ZYX) plus the inverted flag.
inline Eigen::Quaterniond mount_rotation(double yaw_deg, double pitch_deg, double roll_deg, bool inverted = false) {
  RadarMount m;
  m.yaw_deg = yaw_deg;
  m.pitch_deg = pitch_deg;
  m.roll_deg = roll_deg;
  m.inverted = inverted;
  return Eigen::Quaterniond(m.T_base_radar().linear());
}

// The detection a radar at p_world with orientation q and unit velocity v makes of a static
// target at t_world: range |t - p|, ratio cos(alpha) = (t - p) . v / range.
inline Detection detection_of(const Vec3& t_world, const Vec3& p_world, const Eigen::Quaterniond& q_world_radar,
                              const Vec3& v_dir_world) {
  Detection d;
  d.p_world_radar = p_world;
  d.q_world_radar = q_world_radar;
  d.v_dir_world = v_dir_world.normalized();
  d.range_m = (t_world - p_world).norm();
  d.ratio = std::clamp((t_world - p_world).dot(d.v_dir_world) / d.range_m, -1.0, 1.0);
  return d;
}

// A detection from range, alpha and the radar's pose and velocity.
inline Detection detection_at(double range_m, double alpha_deg, const Vec3& p_world,
                              const Eigen::Quaterniond& q_world_radar, const Vec3& v_dir_world) {
  Detection d;
  d.p_world_radar = p_world;
  d.q_world_radar = q_world_radar;
  d.v_dir_world = v_dir_world.normalized();
  d.range_m = range_m;
  d.ratio = std::cos(alpha_deg * kDeg);
  return d;
}

// The test's own field-of-view predicate (independent of sensor_window.cpp).
inline bool sees(const Vec3& d_radar, double fov_azimuth_deg, double fov_elevation_deg) {
  const double el = std::atan2(d_radar.z(), std::hypot(d_radar.x(), d_radar.y()));
  const double az = std::atan2(d_radar.y(), d_radar.x());
  return std::abs(el) <= fov_elevation_deg * kDeg && std::abs(az) <= fov_azimuth_deg * kDeg;
}

// A detection of a radar at (x, 0, 0.2) driving along +x and looking left (boresight +y).
inline Detection left_looking_detection(double x, double range_m, double ratio, double ratio_sigma, long track_id) {
  Detection d;
  d.p_world_radar = Vec3(x, 0.0, 0.2);
  d.v_dir_world = Vec3::UnitX();
  d.q_world_radar = Eigen::Quaterniond(Eigen::AngleAxisd(90.0 * kDeg, Vec3::UnitZ()));
  d.range_m = range_m;
  d.ratio = std::clamp(ratio, -1.0, 1.0);
  d.ratio_sigma = ratio_sigma;
  d.track_id = track_id;
  return d;
}

// A track's radar positions (xy) and ranges: what the track fits take.
inline std::vector<Vec2> positions(const std::vector<Detection>& ds) {
  std::vector<Vec2> out;
  for (const Detection& d : ds) out.push_back(d.p_world_radar.head<2>());
  return out;
}

inline std::vector<double> ranges(const std::vector<Detection>& ds) {
  std::vector<double> out;
  for (const Detection& d : ds) out.push_back(d.range_m);
  return out;
}

// Every detection of one track (all of `track_id`) pushed through `fusion` on `side`, then
// the track ended: what the fusion released, in order.
inline std::vector<FusedDetection> fuse_track(TrackFusion& fusion, const std::vector<Detection>& track, int side,
                                              long track_id) {
  std::vector<FusedDetection> out;
  for (const Detection& d : track) {
    std::vector<FusedDetection> part = fusion.push(d, side);
    out.insert(out.end(), part.begin(), part.end());
  }
  std::vector<FusedDetection> rest = fusion.end_track(track_id);
  out.insert(out.end(), rest.begin(), rest.end());
  return out;
}

}  // namespace omni::testing_geo
