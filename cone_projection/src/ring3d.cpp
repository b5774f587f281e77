#include "cone_projection/ring3d.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "trig_roots.hpp"

namespace omni {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kDeg = M_PI / 180.0;

// The circle in the sensor frame: d(phi) = a + b cos(phi) + c sin(phi).
struct SensorSinusoid {
  Vec3 a, b, c;
  Vec3 at(double phi) const { return a + b * std::cos(phi) + c * std::sin(phi); }
};

// sum_k w_k d_k(phi)^2 as a trig polynomial of degree 2.
TrigPoly2 weighted_square(const SensorSinusoid& d, const Vec3& w) {
  TrigPoly2 f;
  for (int k = 0; k < 3; ++k) {
    const double a = d.a[k], b = d.b[k], c = d.c[k];
    f.a0 += w[k] * (a * a + 0.5 * (b * b + c * c));
    f.a1 += w[k] * 2.0 * a * b;
    f.b1 += w[k] * 2.0 * a * c;
    f.a2 += w[k] * 0.5 * (b * b - c * c);
    f.b2 += w[k] * b * c;
  }
  return f;
}

// n . d(phi) as a trig polynomial of degree 1.
TrigPoly2 linear(const SensorSinusoid& d, const Vec3& n) {
  return {n.dot(d.a), n.dot(d.b), n.dot(d.c), 0.0, 0.0};
}

// Angles where d(phi) may cross a boundary of the window.
std::vector<double> window_breakpoints(const SensorSinusoid& d, const SensorWindow& window) {
  std::vector<double> out{0.0, kTwoPi};
  auto add = [&out](const TrigPoly2& f) {
    const std::vector<double> z = trig_poly_zeros(f);
    out.insert(out.end(), z.begin(), z.end());
  };
  if (!window.full_azimuth()) {
    for (const double lim : {window.az_min_rad, window.az_max_rad}) {
      // The plane through the sensor holding the ray at azimuth lim: y cos(lim) - x sin(lim) = 0.
      add(linear(d, Vec3(-std::sin(lim), std::cos(lim), 0.0)));
    }
  }
  for (const double lim : {window.el_min_rad, window.el_max_rad}) {
    if (std::abs(lim) >= M_PI / 2) continue;
    if (std::abs(lim) < 1e-12) {
      add(linear(d, Vec3::UnitZ()));  // the horizontal plane
    } else {
      // The cone |elevation| = |lim|: cos^2(lim) z^2 - sin^2(lim) (x^2 + y^2) = 0.
      const double s2 = std::sin(lim) * std::sin(lim), c2 = std::cos(lim) * std::cos(lim);
      add(weighted_square(d, Vec3(-s2, -s2, c2)));
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

Circle3 ring_circle(const Detection& detection) {
  const double v_norm = detection.v_dir_world.norm();
  if (!(v_norm > 1e-9))
    throw std::invalid_argument("ring_circle: detection has no direction of travel (v_dir_world = 0)");
  const Vec3 v = detection.v_dir_world / v_norm;
  const double alpha = std::acos(std::clamp(detection.ratio, -1.0, 1.0));
  return {detection.p_world_radar + detection.range_m * std::cos(alpha) * v, v, detection.range_m * std::sin(alpha)};
}

Iso3 detection_pose(const Detection& detection) {
  Iso3 T = Iso3::Identity();
  T.linear() = detection.q_world_radar.normalized().toRotationMatrix();
  T.translation() = detection.p_world_radar;
  return T;
}

std::vector<AngleInterval> clip_arc(const Circle3& circle, const Iso3& T_world_radar, const SensorWindow& window) {
  std::vector<AngleInterval> out;
  if (window.az_min_rad > window.az_max_rad || window.el_min_rad > window.el_max_rad) return out;
  const Eigen::Matrix3d R_radar_world = T_world_radar.linear().transpose();
  const auto [e1, e2] = circle_basis(circle.normal);
  const SensorSinusoid d{R_radar_world * (circle.centre - T_world_radar.translation()),
                         R_radar_world * (circle.radius * e1), R_radar_world * (circle.radius * e2)};
  if (circle.radius <= 0.0) {
    if (in_window(d.a, window)) out.push_back({0.0, kTwoPi});
    return out;
  }
  const std::vector<double> breaks = window_breakpoints(d, window);
  for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
    const double lo = breaks[i], hi = breaks[i + 1];
    if (hi - lo < 1e-12) continue;
    if (!in_window(d.at(0.5 * (lo + hi)), window)) continue;
    if (!out.empty() && lo - out.back().end_rad < 1e-12) {
      out.back().end_rad = hi;
    } else {
      out.push_back({lo, hi});
    }
  }
  return out;
}

std::vector<AngleInterval> clip_arc_to_fov(const Circle3& circle, const Iso3& T_world_radar, double fov_azimuth_deg,
                                           double fov_elevation_deg) {
  return clip_arc(circle, T_world_radar, fov_window(fov_azimuth_deg, fov_elevation_deg));
}

void weight_by_elevation(std::vector<WeightedVoxel>& voxels, const Iso3& T_world_radar, double sigma_rad,
                         double resolution_m) {
  if (!(sigma_rad > 0.0) || voxels.empty()) return;
  const Iso3 T_radar_world = T_world_radar.inverse();
  std::vector<double> w(voxels.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    const Vec3 q = T_radar_world * voxel_centre(voxels[i].key, resolution_m);
    const double el = std::atan2(q.z(), q.head<2>().norm()) / sigma_rad;
    w[i] = voxels[i].weight * std::exp(-0.5 * el * el);
    sum += w[i];
  }
  if (!(sum > 0.0)) return;
  for (std::size_t i = 0; i < voxels.size(); ++i) voxels[i].weight = w[i] / sum;
}

Ring3dResult project_ring3d(const Detection& detection, const ProjectionOptions& options, double resolution_m,
                            std::optional<double> azimuth_doa_rad, std::optional<double> elevation_doa_rad) {
  Ring3dResult result;
  if (options.max_cross_range_sigma_m > 0.0 &&
      cross_range_sigma_m(detection.range_m, detection.ratio, detection.ratio_sigma) >
          options.max_cross_range_sigma_m) {
    result.reject = ProjectionReject::Uncertain;
    return result;
  }
  const Circle3 circle = ring_circle(detection);
  const SensorWindow window = narrow_by_doa(fov_window(options.fov_azimuth_deg, options.fov_elevation_deg),
                                            azimuth_doa_rad, elevation_doa_rad, options.doa_tolerance_deg * kDeg);
  const std::vector<AngleInterval> arc = clip_arc(circle, detection_pose(detection), window);
  result.voxels = arc_voxels(circle, arc, resolution_m);
  weight_by_elevation(result.voxels, detection_pose(detection), options.ring_elevation_sigma_deg * kDeg, resolution_m);
  for (const AngleInterval& i : arc) result.arc_length_m += circle.radius * i.length();
  if (result.voxels.empty()) result.reject = ProjectionReject::OutsideFov;
  return result;
}

}  // namespace omni
