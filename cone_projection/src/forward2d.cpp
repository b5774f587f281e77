#include "cone_projection/forward2d.hpp"

#include <algorithm>
#include <cmath>

namespace omni {
namespace {

constexpr double kSpreadStepM = 0.01;
constexpr int kMaxSpreadSamples = 2000;

bool uncertain(const Detection& d, const ProjectionOptions& options) {
  return options.max_cross_range_sigma_m > 0.0 && own_cross_range_sigma_m(d) > options.max_cross_range_sigma_m;
}

// The spread of an uncertain detection (see project_forward2d); nullopt when it cannot be
// spread (no motion, no sigma, arc too long), leaving the ordinary rejection.
std::optional<Forward2dResult> spread_forward2d(const Detection& d, PathSide side, const ProjectionOptions& options) {
  const double sigma = std::hypot(d.ratio_sigma, d.odometry_ratio_sigma);
  if (!(sigma > 0.0) || !(d.range_m > 0.0)) return std::nullopt;
  const Vec3 vh(d.v_dir_world.x(), d.v_dir_world.y(), 0.0);
  const Vec3 bh3 = d.q_world_radar * Vec3::UnitX();
  const Vec3 bh(bh3.x(), bh3.y(), 0.0);
  if (vh.norm() < 1e-9 || bh.norm() < 1e-9) return std::nullopt;
  const Vec3 v = vh.normalized(), boresight = bh.normalized();
  const Vec3 left = Vec3::UnitZ().cross(v);
  const double a_lo = std::acos(std::clamp(d.ratio + 3.0 * sigma, -1.0, 1.0));
  const double a_hi = std::acos(std::clamp(d.ratio - 3.0 * sigma, -1.0, 1.0));
  const double arc_m = d.range_m * (a_hi - a_lo);
  if (arc_m > options.spread_max_arc_m) return std::nullopt;
  const int n = std::clamp(static_cast<int>(std::ceil(arc_m / kSpreadStepM)) + 1, 2, kMaxSpreadSamples);
  std::vector<int> sides;
  if (side != PathSide::Unknown)
    sides.push_back(static_cast<int>(side));
  else
    sides = {1, -1};
  const double fov = options.fov_azimuth_deg * M_PI / 180.0;
  Forward2dResult result;
  result.spread = true;
  double total = 0.0;
  for (int k = 0; k < n; ++k) {
    const double a = a_lo + (a_hi - a_lo) * static_cast<double>(k) / static_cast<double>(n - 1);
    const double z = (std::cos(a) - d.ratio) / sigma;
    const double w = std::exp(-0.5 * z * z);
    const bool on_axis = std::sin(a) < 1e-9;  // alpha = 0 or 180 deg: both sides coincide
    std::vector<Vec3> dirs;
    for (int s : sides) {
      if (on_axis && !dirs.empty()) break;
      const Vec3 u = std::cos(a) * v + static_cast<double>(s) * std::sin(a) * left;
      if (std::acos(std::clamp(u.dot(boresight), -1.0, 1.0)) <= fov) dirs.push_back(u);
    }
    // Both mirror points share the sample's weight; a lone one in the field of view takes it all.
    for (const Vec3& u : dirs) {
      result.points.push_back({Vec3(d.p_world_radar + d.range_m * u), w / static_cast<double>(dirs.size())});
      total += w / static_cast<double>(dirs.size());
    }
  }
  if (result.points.empty() || !(total > 0.0)) {
    result.points.clear();
    result.reject = ProjectionReject::OutsideFov;
    return result;
  }
  for (WeightedPoint& p : result.points) p.weight /= total;
  return result;
}

}  // namespace

Forward2dResult project_forward2d(const Detection& detection, PathSide side, const ProjectionOptions& options) {
  if (options.spread_max_arc_m > 0.0 && uncertain(detection, options) &&
      (side != PathSide::Unknown || options.unknown_side == UnknownSide::Split)) {
    if (std::optional<Forward2dResult> spread = spread_forward2d(detection, side, options)) return std::move(*spread);
  }
  Forward2dResult result;
  if (side != PathSide::Unknown) {
    const Side2dResult r = project_planar(detection, static_cast<int>(side), options);
    result.reject = r.reject;
    if (r.p_world) result.points.push_back({*r.p_world, 1.0});
    return result;
  }
  if (options.unknown_side == UnknownSide::Skip) {
    result.reject = ProjectionReject::AmbiguousSide;
    return result;
  }
  const Side2dResult left = project_planar(detection, 1, options);
  const Side2dResult right = project_planar(detection, -1, options);
  if (left.reject == ProjectionReject::NoMotion || left.reject == ProjectionReject::Uncertain) {
    result.reject = left.reject;  // both mirror points share range and angle
    return result;
  }
  for (const Side2dResult* r : {&left, &right}) {
    if (!r->p_world) continue;
    const bool same_as_first = !result.points.empty() &&
                               (result.points.front().p_world - *r->p_world).norm() < 1e-9 * (1.0 + detection.range_m);
    if (!same_as_first) result.points.push_back({*r->p_world, 1.0});
  }
  if (result.points.empty()) {
    result.reject = ProjectionReject::OutsideFov;
    return result;
  }
  for (WeightedPoint& p : result.points) p.weight = 1.0 / static_cast<double>(result.points.size());
  return result;
}

}  // namespace omni
