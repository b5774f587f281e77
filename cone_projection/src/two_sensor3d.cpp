#include "cone_projection/two_sensor3d.hpp"

#include <algorithm>
#include <cmath>

#include "cone_projection/ring3d.hpp"
#include "cone_projection/sensor_window.hpp"

namespace omni {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The candidate seen from a detection's sensor, in its frame.
Vec3 in_sensor_frame(const Vec3& p_world, const Detection& d) {
  return d.q_world_radar.normalized().conjugate() * (p_world - d.p_world_radar);
}

double angle_difference(double x, double y) {
  return std::abs(std::remainder(x - y, 2.0 * M_PI));
}

// True when no given DOA angle differs from the candidate's by more than tolerance_rad.
bool doa_agrees(const Vec3& d_radar, const DoaObservation& doa, double tolerance_rad) {
  if (doa.azimuth_rad && angle_difference(azimuth_of(d_radar), *doa.azimuth_rad) > tolerance_rad) return false;
  if (doa.elevation_rad && std::abs(elevation_of(d_radar) - *doa.elevation_rad) > tolerance_rad) return false;
  return true;
}

// Keeps the candidates satisfying keep; sets reject when none is left.
template <class Keep>
void filter(std::vector<Vec3>& candidates, TwoSensorReject why, TwoSensorReject& reject, Keep keep) {
  if (reject != TwoSensorReject::None) return;
  std::erase_if(candidates, [&](const Vec3& p) { return !keep(p); });
  if (candidates.empty()) reject = why;
}

}  // namespace

TwoSensorResult intersect_two_sensors(const Detection& a, const Detection& b, const ProjectionOptions& options,
                                      const DoaObservation& doa_a, const DoaObservation& doa_b) {
  TwoSensorResult result;
  const CircleMeeting meeting = meet_circles(ring_circle(a), ring_circle(b), options.two_sensor_gap_m);
  result.gap_m = meeting.gap_m;
  std::vector<Vec3> candidates = meeting.points_world;
  if (candidates.empty()) {
    result.reject = TwoSensorReject::NoIntersection;
    return result;
  }
  const SensorWindow fov = fov_window(options.fov_azimuth_deg, options.fov_elevation_deg);
  filter(candidates, TwoSensorReject::OutsideFov, result.reject,
         [&](const Vec3& p) { return in_window(in_sensor_frame(p, a), fov) && in_window(in_sensor_frame(p, b), fov); });
  if (options.ground_constraint) {
    filter(candidates, TwoSensorReject::BelowGround, result.reject,
           [&](const Vec3& p) { return p.z() >= options.ground_z_m - options.two_sensor_gap_m; });
  }
  const double tol = options.doa_tolerance_deg * kDeg;
  filter(candidates, TwoSensorReject::DoaMismatch, result.reject, [&](const Vec3& p) {
    return doa_agrees(in_sensor_frame(p, a), doa_a, tol) && doa_agrees(in_sensor_frame(p, b), doa_b, tol);
  });
  if (result.reject != TwoSensorReject::None) return result;
  const double w = 1.0 / static_cast<double>(candidates.size());
  for (const Vec3& p : candidates) result.points.push_back({p, w});
  return result;
}

std::vector<SensorPairing> associate_two_sensors(const std::vector<Detection>& a, const std::vector<Detection>& b,
                                                 double gap_tolerance_m) {
  std::vector<Circle3> circles_b;
  circles_b.reserve(b.size());
  for (const Detection& d : b) circles_b.push_back(ring_circle(d));
  std::vector<SensorPairing> candidates;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Circle3 ca = ring_circle(a[i]);
    for (std::size_t j = 0; j < b.size(); ++j) {
      const Circle3& cb = circles_b[j];
      const Vec3 between = cb.centre - ca.centre;
      if (between.norm() > ca.radius + cb.radius + gap_tolerance_m) continue;
      if (parallel_circles(ca, cb) && std::abs(between.dot(ca.normal)) > gap_tolerance_m) continue;
      const double gap_m = meet_circles(ca, cb, gap_tolerance_m).gap_m;
      if (gap_m <= gap_tolerance_m) candidates.push_back({i, j, gap_m});
    }
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const SensorPairing& x, const SensorPairing& y) { return x.gap_m < y.gap_m; });
  std::vector<char> used_a(a.size(), 0), used_b(b.size(), 0);
  std::vector<SensorPairing> out;
  for (const SensorPairing& c : candidates) {
    if (used_a[c.index_a] || used_b[c.index_b]) continue;
    used_a[c.index_a] = used_b[c.index_b] = 1;
    out.push_back(c);
  }
  return out;
}

}  // namespace omni
