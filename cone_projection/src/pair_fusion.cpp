#include "cone_projection/pair_fusion.hpp"

#include <algorithm>
#include <cmath>

#include "round_reflector_fit.hpp"

namespace omni {
namespace {

// Whether the direction u (world) lies in the field of view of the radar of detection d.
bool in_view(const Detection& d, const Vec3& u, const ProjectionOptions& options) {
  const Vec3 r = d.q_world_radar.conjugate() * u;
  const double azimuth = std::atan2(r.y(), r.x());
  const double elevation = std::atan2(r.z(), std::hypot(r.x(), r.y()));
  return std::abs(azimuth) <= options.fov_azimuth_deg * M_PI / 180.0 &&
         std::abs(elevation) <= options.fov_elevation_deg * M_PI / 180.0;
}
// RMS range residuals closer than this (m) do not tell a point from a pole.
constexpr double kModelTie_m = 5e-4;
// The fit uses the newest this many sightings (two per pair), as TrackFusion does.
constexpr std::size_t kMaxSightings = 2048;

}  // namespace

void PairFusion::refit(Track& track) {
  Vec3 initial;
  if (track.centre) {
    initial = *track.centre;
  } else if (track.own_n > 0) {
    initial = track.own_sum / static_cast<double>(track.own_n);
  } else if (!track.waiting.empty()) {
    initial = track.waiting.front().pair.own.front().p_world;
  } else {
    return;
  }
  // The odometry's walk moves both radars of a pair alike (one body, one moment): it walks 0
  // between a pair's two sightings and the body's travel between pairs.
  const double walk = options_.track_fusion_walk_per_sqrt_m;
  std::vector<double> steps;
  if (walk > 0.0) {
    for (std::size_t k = 1; k < track.radar.size(); ++k)
      steps.push_back(k % 2 == 1 ? 0.0 : (track.radar[k] - track.radar[k - 2]).head<2>().norm());
  }
  const auto point =
      detail::fit_round_reflector<3>(track.radar, track.range_m, initial, options_.track_fusion_max_radius_m,
                                     options_.track_fusion_max_rms_m, {}, false, walk, steps);
  std::vector<Vec2> radar_xy;
  radar_xy.reserve(track.radar.size());
  for (const Vec3& x : track.radar) radar_xy.push_back(x.head<2>());
  const auto pole = detail::fit_round_reflector<2>(radar_xy, track.range_m, Vec2(initial.head<2>()),
                                                   options_.track_fusion_max_radius_m, options_.track_fusion_max_rms_m,
                                                   {}, false, walk, steps);
  track.centre.reset();
  // The pole has one parameter fewer: it is kept unless the point explains the ranges clearly
  // better (a pole's ranges are also a point's at the mid-height of two radars, exactly).
  if (pole && (!point || pole->rms_m <= point->rms_m + kModelTie_m)) {
    track.centre = Vec3(pole->centre.x(), pole->centre.y(), 0.0);
    track.cov.setZero();
    track.cov.topLeftCorner<2, 2>() = pole->cov;
    track.vertical = true;
    track.radius_m = pole->radius_m;
  } else if (point) {
    track.centre = point->centre;
    track.cov = point->cov;
    track.vertical = false;
    track.radius_m = point->radius_m;
  }
}

void PairFusion::report_fit(const Key& key, const Track& track, bool final) {
  if (!report_fits_ || !track.centre) return;
  const bool same_from_anywhere = !track.vertical || track.radius_m > 0.0;
  fits_.push_back({key.first, key.second, *track.centre, track.cov, track.vertical, same_from_anywhere, final});
}

FusedPair PairFusion::place(const Track& track, const FusedPair& pair) const {
  FusedPair out = pair;
  out.p_world.reset();
  if (!track.centre) return out;
  // From a radar to where the fit echoes: a pole at the radar's own height.
  auto towards = [&](const Vec3& radar) {
    Vec3 to = *track.centre - radar;
    if (track.vertical) to.z() = 0.0;
    return to;
  };
  const Vec3 to = towards(pair.a.p_world_radar);
  const double dist = to.norm();
  if (dist < 1e-6) return out;
  const Vec3 u = to / dist;
  const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - u * u.transpose();
  const double sigma = pair.a.range_m / dist * std::sqrt(std::max(0.0, (P * track.cov * P).trace()));
  const Vec3 q = pair.a.p_world_radar + pair.a.range_m * u;
  const double gate = options_.max_cross_range_sigma_m > 0.0 ? options_.max_cross_range_sigma_m : 1e300;
  if (sigma > gate) return out;
  // The ranges of a straight pass are the same from the fitted point's mirror image across the
  // path: a fit on the far side, out of both radars' view, is not the reflector. (Its own
  // intersections are no check: they carry each detection's v_D / v_R, and so the odometry's
  // velocity noise, and lie centimetres to decimetres off where the fit is millimetres.)
  const Vec3 to_b = towards(pair.b.p_world_radar);
  if (!in_view(pair.a, u, options_) || to_b.norm() < 1e-6 || !in_view(pair.b, to_b.normalized(), options_)) return out;
  out.p_world = q;
  out.cross_range_sigma_m = sigma;
  return out;
}

std::vector<FusedPair> PairFusion::release(Track& track, bool all) {
  std::vector<FusedPair> out;
  std::vector<Waiting> still;
  const std::size_t n = track.pushed;
  for (Waiting& w : track.waiting) {
    FusedPair f = place(track, w.pair);
    const bool sharp = f.p_world && f.cross_range_sigma_m <= options_.track_fusion_release_sigma_m;
    const bool waited = n - w.index >= static_cast<std::size_t>(options_.track_fusion_max_wait);
    if (all || sharp || waited) {
      if (f.p_world) ++fused_;
      out.push_back(std::move(f));
    } else {
      still.push_back(std::move(w));
    }
  }
  track.waiting = std::move(still);
  return out;
}

std::vector<FusedPair> PairFusion::push(const Detection& a, const Detection& b, std::vector<WeightedPoint> own) {
  const Key key(a.track_id, b.track_id);
  Track& track = tracks_[key];
  const std::size_t index = track.pushed++;
  if (track.radar.size() + 2 > kMaxSightings) {
    const auto drop = static_cast<std::ptrdiff_t>(kMaxSightings / 4);
    track.radar.erase(track.radar.begin(), track.radar.begin() + drop);
    track.range_m.erase(track.range_m.begin(), track.range_m.begin() + drop);
  }
  track.radar.push_back(a.p_world_radar);
  track.range_m.push_back(a.range_m);
  track.radar.push_back(b.p_world_radar);
  track.range_m.push_back(b.range_m);
  if (own.size() == 1) {
    track.own_sum += own.front().p_world;
    ++track.own_n;
  }
  track.waiting.push_back({FusedPair{a, b, std::move(own), std::nullopt, 0.0}, index});
  if (static_cast<int>(index + 1) < options_.track_fusion_min_detections) return {};
  refit(track);
  report_fit(key, track, false);
  return release(track, false);
}

std::vector<FusedPair> PairFusion::end_track(int sensor, long track_id) {
  std::vector<FusedPair> out;
  for (auto it = tracks_.begin(); it != tracks_.end();) {
    const long id = sensor == 0 ? it->first.first : it->first.second;
    if (id != track_id) {
      ++it;
      continue;
    }
    Track& track = it->second;
    if (!track.waiting.empty() && track.range_m.size() >= 10) refit(track);
    report_fit(it->first, track, true);
    std::vector<FusedPair> part = release(track, true);
    out.insert(out.end(), std::make_move_iterator(part.begin()), std::make_move_iterator(part.end()));
    it = tracks_.erase(it);
  }
  return out;
}

std::vector<FusedPair> PairFusion::flush() {
  std::vector<FusedPair> out;
  for (auto& [key, track] : tracks_) {
    if (!track.waiting.empty() && track.range_m.size() >= 10) refit(track);
    report_fit(key, track, true);
    std::vector<FusedPair> part = release(track, true);
    out.insert(out.end(), std::make_move_iterator(part.begin()), std::make_move_iterator(part.end()));
  }
  tracks_.clear();
  return out;
}

}  // namespace omni
