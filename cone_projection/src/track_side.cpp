#include "cone_projection/track_side.hpp"

#include <algorithm>
#include <cmath>

#include "cone_projection/bearing_spread.hpp"
#include "cone_projection/side2d.hpp"

namespace omni {
namespace {

// As TrackFusion: the newest this many detections of a track vote (bounded work and memory).
constexpr std::size_t kMaxSightings = 1024;
// Up to this many detections every one refits; beyond, the fit is renewed when the track has grown
// by a sixteenth (the work per detection stays bounded while the fit keeps up with the track).
constexpr std::size_t kRefitEvery = 64;

}  // namespace

std::optional<Vec2> mirror_across_path(const Detection& d, const Vec2& p_xy) {
  const Vec2 v = d.v_dir_world.head<2>();
  if (v.norm() < 1e-9) return std::nullopt;
  const Vec2 v_hat = v.normalized(), left(-v_hat.y(), v_hat.x());
  const Vec2 rel = p_xy - d.p_world_radar.head<2>();
  return Vec2(p_xy - 2.0 * rel.dot(left) * left);
}

UndecidedPlacement place_undecided(const Detection& d, const TrackPointFit& fit, const ProjectionOptions& options) {
  UndecidedPlacement out;
  const std::optional<Vec2> mirror = mirror_across_path(d, fit.centre_xy);
  const Vec2 x = d.p_world_radar.head<2>();
  const Vec2 to_centre = fit.centre_xy - x;
  const double dist = to_centre.norm();
  if (!mirror || dist < 1e-6) {
    out.reject = ProjectionReject::NoMotion;
    return out;
  }
  const Vec2 v_hat = d.v_dir_world.head<2>().normalized(), left(-v_hat.y(), v_hat.x());
  if (std::abs(to_centre.dot(left)) > options.undecided_split_max_offset_m) {
    out.reject = ProjectionReject::AmbiguousSide;
    return out;
  }
  const Vec2 u = to_centre / dist, u_perp(-u.y(), u.x());
  const double sigma = d.range_m / dist * std::sqrt(std::max(0.0, u_perp.dot(fit.cov_xy * u_perp)));
  if (options.max_cross_range_sigma_m > 0.0 && sigma > options.max_cross_range_sigma_m) {
    // Too rough to place: spread about the bearings to the reflector and to its mirror image,
    // half a hit each (bearing_spread.hpp), when options.spread_max_arc_m allows.
    for (const Vec2& c : {fit.centre_xy, *mirror}) {
      std::vector<WeightedPoint> arc = spread_about_bearing(d, (c - x).normalized(), sigma, 0, options);
      if (arc.empty()) {
        out.points.clear();
        break;
      }
      for (WeightedPoint& p : arc) p.weight *= 0.5;
      out.points.insert(out.points.end(), arc.begin(), arc.end());
    }
    if (out.points.empty())
      out.reject = ProjectionReject::Uncertain;
    else
      out.spread = true;
    return out;
  }
  for (const Vec2& c : {fit.centre_xy, *mirror}) {
    const Vec2 w = (c - x).normalized();
    const Vec3 p(d.p_world_radar + d.range_m * Vec3(w.x(), w.y(), 0.0));
    if (!out.points.empty() && (out.points.front().p_world - p).norm() < 1e-9 * (1.0 + d.range_m)) break;
    out.points.push_back({p, 1.0});
  }
  for (WeightedPoint& p : out.points) p.weight = 1.0 / static_cast<double>(out.points.size());
  return out;
}

double TrackSideVote::add(const Detection& d) {
  own_llr_ += side_log_likelihood_ratio(d, model_);
  detections_.push_back(d);
  if (detections_.size() > kMaxSightings)
    detections_.erase(detections_.begin(), detections_.begin() + static_cast<std::ptrdiff_t>(kMaxSightings / 4));
  const std::size_t n = detections_.size();
  if (n >= static_cast<std::size_t>(std::max(4, options_.track_fusion_min_detections)) && n >= next_refit_) {
    refit();
    next_refit_ = n < kRefitEvery ? n + 1 : n + n / 16;
  } else if (fit_) {
    fit_llr_ += side_log_likelihood_ratio_toward(d, fit_->centre_xy, model_);
  }
  return llr();
}

void TrackSideVote::refit() {
  std::vector<Vec2> radar_xy;
  std::vector<double> range_m;
  std::vector<DoaBearing> bearings;
  radar_xy.reserve(detections_.size());
  range_m.reserve(detections_.size());
  // The start: the detections' own points on the left, weighted by their inverse cross-range
  // variance (the fit is the same on either side for a straight path: only the bearings decide).
  Vec2 initial = Vec2::Zero();
  double total = 0.0;
  for (const Detection& d : detections_) {
    radar_xy.push_back(d.p_world_radar.head<2>());
    range_m.push_back(d.range_m);
    if (const std::optional<DoaBearing> b = doa_bearing(d, model_)) bearings.push_back(*b);
    if (const std::optional<Vec3> p = own_planar_point(d, 1)) {
      const double s = std::max(own_cross_range_sigma_m(d), 1e-3);
      const double w = std::isfinite(s) ? 1.0 / (s * s) : 0.0;
      initial += w * p->head<2>();
      total += w;
    }
  }
  if (fit_) {
    initial = fit_->centre_xy;
  } else if (total > 0.0) {
    initial /= total;
  } else {
    return;
  }
  fit_ = fit_track_point(radar_xy, range_m, initial, options_, bearings);
  fit_llr_ = 0.0;
  if (!fit_) return;
  for (const Detection& d : detections_) fit_llr_ += side_log_likelihood_ratio_toward(d, fit_->centre_xy, model_);
}

}  // namespace omni
