#include "cone_projection/track_fusion.hpp"

#include <algorithm>
#include <cmath>

#include "cone_projection/side2d.hpp"
#include "round_reflector_fit.hpp"

namespace omni {
namespace {

// The fit uses the newest this many sightings of a track: bounded time and memory on a track
// that lasts minutes (a wall passed slowly, a robot creeping); a reflector's place is long
// settled by then. The oldest quarter goes when the bound is reached.
constexpr std::size_t kMaxSightings = 1024;

template <class T>
void drop_oldest(std::vector<T>& v, std::size_t n) {
  v.erase(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(std::min(n, v.size())));
}

}  // namespace

std::optional<Vec3> own_planar_point(const Detection& d, int side) {
  const Vec3 vh(d.v_dir_world.x(), d.v_dir_world.y(), 0.0);
  if (vh.norm() < 1e-9) return std::nullopt;
  const Vec3 v = vh.normalized();
  const double alpha = std::acos(std::clamp(d.ratio, -1.0, 1.0));
  const Vec3 normal = Vec3::UnitZ().cross(v) * static_cast<double>(side);
  return Vec3(d.p_world_radar + d.range_m * (std::cos(alpha) * v + std::sin(alpha) * normal));
}

std::optional<TrackPointFit> fit_track_point(const std::vector<Vec2>& radar_xy, const std::vector<double>& range_m,
                                             const Vec2& initial_xy, const ProjectionOptions& options,
                                             const std::vector<DoaBearing>& bearings) {
  // Short tracks see too little of the range curve to tell the radius from the distance: the
  // centre then slides along the line of sight, which leaves the bearing, and so the placed
  // points, alone (their error is taken from the bearing's covariance). A wall's ranges are a
  // distant point's; beyond the largest radius the track keeps its own angles.
  std::vector<detail::BearingSighting> rows;
  rows.reserve(bearings.size());
  for (const DoaBearing& b : bearings) rows.push_back({b.radar_xy, b.bearing, b.sigma_rad});
  auto fit = detail::fit_round_reflector<2>(radar_xy, range_m, initial_xy, options.track_fusion_max_radius_m,
                                            options.track_fusion_max_rms_m, rows);
  if (!rows.empty() && radar_xy.size() >= 2 && (radar_xy.back() - radar_xy.front()).norm() > 1e-6) {
    // The ranges of a straight track are the same from a reflector and from its mirror image
    // across the path: two minima, which the bearings tell apart. Both are tried.
    const Vec2 a = radar_xy.front(), u = (radar_xy.back() - a).normalized(), left(-u.y(), u.x());
    const Vec2 mirrored = initial_xy - 2.0 * (initial_xy - a).dot(left) * left;
    auto other = detail::fit_round_reflector<2>(radar_xy, range_m, mirrored, options.track_fusion_max_radius_m,
                                                options.track_fusion_max_rms_m, rows);
    if (other && (!fit || other->cost < fit->cost)) fit = std::move(other);
  }
  if (!fit) return std::nullopt;
  TrackPointFit out;
  out.centre_xy = fit->centre;
  out.radius_m = fit->radius_m;
  out.cov_xy = fit->cov;
  out.rms_m = fit->rms_m;
  out.n = fit->n;
  return out;
}

void TrackFusion::refit(Track& track) {
  Vec2 initial = Vec2::Zero();
  if (track.fit) {
    initial = track.fit->centre_xy;
  } else {
    // The detections' own points, weighted by their inverse cross-range variance.
    double total = 0.0;
    for (std::size_t k = 0; k < track.own_xy.size(); ++k) {
      initial += track.own_w[k] * track.own_xy[k];
      total += track.own_w[k];
    }
    if (!(total > 0.0)) return;
    initial /= total;
  }
  track.fit = fit_track_point(track.radar_xy, track.range_m, initial, options_);
}

FusedDetection TrackFusion::place(const Track& track, const Detection& d) const {
  FusedDetection out;
  out.detection = d;
  out.side = track.side;
  out.cross_range_sigma_m = cross_range_sigma_m(d.range_m, d.ratio, d.ratio_sigma);
  if (!track.fit) return out;
  const TrackPointFit& f = *track.fit;
  const Vec2 x = d.p_world_radar.head<2>();
  const Vec2 to_centre = f.centre_xy - x;
  const double dist = to_centre.norm();
  const Vec3 vh(d.v_dir_world.x(), d.v_dir_world.y(), 0.0);
  if (dist < 1e-6 || vh.norm() < 1e-9) return out;
  const Vec2 u = to_centre / dist;
  const Vec2 u_perp(-u.y(), u.x());
  const double sigma = d.range_m / dist * std::sqrt(std::max(0.0, u_perp.dot(f.cov_xy * u_perp)));
  const Vec2 v = vh.head<2>().normalized();
  const double cross = v.x() * u.y() - v.y() * u.x();  // > 0: left of the path
  const bool same_side = cross * static_cast<double>(track.side) >= -1e-3;
  const Vec3 b3 = d.q_world_radar * Vec3::UnitX();
  const Vec2 b = Vec2(b3.x(), b3.y()).normalized();
  const bool in_fov = std::acos(std::clamp(u.dot(b), -1.0, 1.0)) <= options_.fov_azimuth_deg * M_PI / 180.0;
  const double gate = options_.max_cross_range_sigma_m > 0.0 ? options_.max_cross_range_sigma_m : 1e300;
  if (!same_side || !in_fov || !(sigma < out.cross_range_sigma_m) || sigma > gate) return out;
  out.p_world = Vec3(d.p_world_radar + d.range_m * Vec3(u.x(), u.y(), 0.0));
  out.cross_range_sigma_m = sigma;
  return out;
}

std::vector<FusedDetection> TrackFusion::release(Track& track, bool all) {
  std::vector<FusedDetection> out;
  std::vector<Waiting> still;
  const std::size_t n = track.pushed;
  for (const Waiting& w : track.waiting) {
    FusedDetection f = place(track, w.detection);
    const bool sharp = f.p_world && f.cross_range_sigma_m <= options_.track_fusion_release_sigma_m;
    const bool waited = n - w.index >= static_cast<std::size_t>(options_.track_fusion_max_wait);
    if (all || sharp || waited) {
      ++(f.p_world ? fused_ : unfused_);
      out.push_back(std::move(f));
    } else {
      still.push_back(w);
    }
  }
  track.waiting = std::move(still);
  return out;
}

std::vector<FusedDetection> TrackFusion::push(const Detection& d, int side) {
  Track& track = tracks_[d.track_id];
  if (track.side != side) {
    // A side change (a forward2d track that decided after some of it was mapped) starts afresh.
    track = Track{};
    track.side = side;
  }
  track.waiting.push_back({d, track.pushed++});
  track.radar_xy.push_back(d.p_world_radar.head<2>());
  track.range_m.push_back(d.range_m);
  if (const std::optional<Vec3> p = own_planar_point(d, side)) {
    const double s = std::max(cross_range_sigma_m(d.range_m, d.ratio, d.ratio_sigma), 1e-3);
    track.own_xy.push_back(p->head<2>());
    track.own_w.push_back(std::isfinite(s) ? 1.0 / (s * s) : 0.0);
  }
  if (track.radar_xy.size() > kMaxSightings) {
    const std::size_t drop = kMaxSightings / 4;
    drop_oldest(track.radar_xy, drop);
    drop_oldest(track.range_m, drop);
    drop_oldest(track.own_xy, drop);
    drop_oldest(track.own_w, drop);
  }
  if (track.pushed < static_cast<std::size_t>(options_.track_fusion_min_detections)) return {};
  refit(track);
  return release(track, false);
}

std::vector<FusedDetection> TrackFusion::end_track(long track_id) {
  auto it = tracks_.find(track_id);
  if (it == tracks_.end()) return {};
  Track& track = it->second;
  if (!track.waiting.empty() && track.range_m.size() >= 4) refit(track);
  std::vector<FusedDetection> out = release(track, true);
  tracks_.erase(it);
  return out;
}

std::vector<FusedDetection> TrackFusion::flush() {
  std::vector<FusedDetection> out;
  while (!tracks_.empty()) {
    std::vector<FusedDetection> part = end_track(tracks_.begin()->first);
    out.insert(out.end(), part.begin(), part.end());
  }
  return out;
}

}  // namespace omni
