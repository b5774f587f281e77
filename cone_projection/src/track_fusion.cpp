#include "cone_projection/track_fusion.hpp"

#include <algorithm>
#include <cmath>

#include "cone_projection/bearing_spread.hpp"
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

// A wall fit is trusted only when the track saw enough of its ranges to tell a wall from a
// point: the ranges a point reflector at the wall's middle foot point would give depart from
// the wall's by kWallApertureFactor times the range error somewhere along the track (a short
// track of a can, whose round fit failed, is nearly straight too).
constexpr double kWallApertureFactor = 8.0;
constexpr double kWallRangeSigma_m = 1e-3;

bool told_from_a_point(const std::vector<Vec2>& radar_xy, const TrackWallFit& wall) {
  const Vec2& mid = radar_xy[radar_xy.size() / 2];
  const Vec2 foot = mid + (wall.offset_m - wall.normal_xy.dot(mid)) * wall.normal_xy;
  double departure = 0.0;
  for (const Vec2& x : radar_xy)
    departure = std::max(departure, (foot - x).norm() - (wall.offset_m - wall.normal_xy.dot(x)));
  return departure >= kWallApertureFactor * std::max(wall.rms_m, kWallRangeSigma_m);
}

// A track is split where kSplitRun consecutive ranges miss its fit's prediction by more than
// kSplitSigmas times the fit's RMS (at least kSplitMin_m).
constexpr std::size_t kSplitRun = 3;
constexpr double kSplitSigmas = 5.0;
constexpr double kSplitMin_m = 0.005;
// The same test on the ratio v_D / v_R, against the slope of the fit's range curve at the
// detection's position: where two reflectors' peaks crossed, the ranges part slowly (by the
// difference of their ratios per metre) but the ratios differ at once. The ratio's standard
// error adds its window fit's, the odometry's parts and this floor (the window's slope is an
// average over its span, the fit's at its centre).
constexpr double kSplitRatioFloor = 0.01;
// A fit whose slopes miss the sightings' ratios by more than this RMS, in their standard errors,
// is refuted by them (TrackFusion::ratios_agree).
constexpr double kModelRatioSigmas = 3.0;

// Within this angle of the track's direction of travel (seen from the track's middle), a
// reflector's range curve cannot tell its radius (see fit_round_reflector's point fallback).
constexpr double kNearAxisDeg = 30.0;

bool near_line_of_travel(const std::vector<Vec2>& radar_xy, const Vec2& centre_xy) {
  const Vec2 travel = radar_xy.back() - radar_xy.front();
  const Vec2 to = centre_xy - radar_xy[radar_xy.size() / 2];
  if (travel.norm() < 1e-9 || to.norm() < 1e-9) return false;
  return travel.normalized().dot(to.normalized()) >= std::cos(kNearAxisDeg * M_PI / 180.0);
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
  // A near-axis track's radius fit need not converge; its point fit is tried when a wall's fit
  // competes with it (TrackFusion::refit) or the bearings tell it from a wall.
  const bool point_fallback = options.track_fusion_walls;
  auto fit = detail::fit_round_reflector<2>(radar_xy, range_m, initial_xy, options.track_fusion_max_radius_m,
                                            options.track_fusion_max_rms_m, rows, point_fallback,
                                            options.track_fusion_walk_per_sqrt_m);
  if (!rows.empty() && radar_xy.size() >= 2 && (radar_xy.back() - radar_xy.front()).norm() > 1e-6) {
    // The ranges of a straight track are the same from a reflector and from its mirror image
    // across the path: two minima, which the bearings tell apart. Both are tried.
    const Vec2 a = radar_xy.front(), u = (radar_xy.back() - a).normalized(), left(-u.y(), u.x());
    const Vec2 mirrored = initial_xy - 2.0 * (initial_xy - a).dot(left) * left;
    auto other = detail::fit_round_reflector<2>(radar_xy, range_m, mirrored, options.track_fusion_max_radius_m,
                                                options.track_fusion_max_rms_m, rows, point_fallback,
                                                options.track_fusion_walk_per_sqrt_m);
    if (other && (!fit || other->cost < fit->cost)) fit = std::move(other);
  }
  if (!fit) return std::nullopt;
  TrackPointFit out;
  out.centre_xy = fit->centre;
  out.radius_m = fit->radius_m;
  out.cov_xy = fit->cov;
  out.rms_m = fit->rms_m;
  out.n = fit->n;
  out.radius_failed = fit->radius_failed;
  return out;
}

std::optional<TrackWallFit> fit_track_wall(const std::vector<Vec2>& radar_xy, const std::vector<double>& range_m,
                                           const Vec2& initial_normal_xy, const ProjectionOptions& options) {
  constexpr int kMaxIterations = 30;
  constexpr double kStepTolerance_rad = 1e-9;
  constexpr double kMinRangeSigma_m = 5e-4;  // as the round fit's: the covariance's RMS floor
  const std::size_t n = radar_xy.size();
  if (n < 4 || range_m.size() != n || !(initial_normal_xy.norm() > 1e-9)) return std::nullopt;
  // Positions about their mean: the offset is then nearly uncorrelated with the direction.
  Vec2 mean = Vec2::Zero();
  for (const Vec2& x : radar_xy) mean += x;
  mean /= static_cast<double>(n);
  // The offset is linear given the direction: c(phi) = mean of (r_k + n . (x_k - mean)).
  auto cost_at = [&](double phi, double& offset) {
    const Vec2 nrm(std::cos(phi), std::sin(phi));
    offset = 0.0;
    for (std::size_t k = 0; k < n; ++k) offset += range_m[k] + nrm.dot(radar_xy[k] - mean);
    offset /= static_cast<double>(n);
    double cost = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const double e = offset - nrm.dot(radar_xy[k] - mean) - range_m[k];
      cost += e * e;
    }
    return cost;
  };
  // Gauss-Newton sums at phi: residual e_k = c - n(phi) . y_k - r_k with y_k = x_k - mean, so
  // de_k/dphi = -t(phi) . y_k (t = dn/dphi), whose sum over the centred y_k is zero: the offset's
  // column does not couple. Returns J'J; J'e into jte.
  auto sums = [&](double phi, double offset, double& jte) {
    const Vec2 nrm(std::cos(phi), std::sin(phi)), t(-std::sin(phi), std::cos(phi));
    double jtj = 0.0;
    jte = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      const Vec2 y = radar_xy[k] - mean;
      const double j = -t.dot(y);
      jtj += j * j;
      jte += j * (offset - nrm.dot(y) - range_m[k]);
    }
    return jtj;
  };
  double phi = std::atan2(initial_normal_xy.y(), initial_normal_xy.x());
  double offset = 0.0;
  double cost = cost_at(phi, offset);
  double lambda = 1e-3;
  bool converged = false;
  for (int it = 0; it < kMaxIterations && !converged; ++it) {
    double jte = 0.0;
    const double jtj = sums(phi, offset, jte);
    if (!(jtj > 1e-18)) return std::nullopt;  // no travel across the normal: its direction is free
    bool stepped = false;
    for (int tries = 0; tries < 10 && !stepped; ++tries) {
      const double step = -jte / (jtj * (1.0 + lambda));
      double trial_offset = 0.0;
      const double trial = cost_at(phi + step, trial_offset);
      if (trial <= cost) {
        converged = std::abs(step) < kStepTolerance_rad || cost - trial <= 1e-12 * cost;
        phi += step;
        offset = trial_offset;
        cost = trial;
        lambda = std::max(lambda * 0.1, 1e-9);
        stepped = true;
      } else {
        lambda *= 10.0;
      }
    }
    if (!stepped) converged = true;  // no descent left: at the minimum to rounding
  }
  if (!converged) return std::nullopt;
  const Vec2 nrm(std::cos(phi), std::sin(phi));
  for (const Vec2& x : radar_xy)
    if (offset - nrm.dot(x - mean) <= 0.0) return std::nullopt;  // a radar position behind the wall
  double unused = 0.0;
  const double jtj = sums(phi, offset, unused);
  const double rms = std::sqrt(cost / static_cast<double>(n));
  if (rms > options.track_fusion_max_rms_m || !(jtj > 1e-18)) return std::nullopt;
  TrackWallFit out;
  out.normal_xy = nrm;
  out.offset_m = offset + nrm.dot(mean);
  const double dof = static_cast<double>(n) - 2.0;  // n >= 4
  const double sigma = std::max(rms * std::sqrt(static_cast<double>(n) / dof), kMinRangeSigma_m);
  out.normal_sigma_rad = sigma / std::sqrt(jtj);
  if (options.track_fusion_walk_per_sqrt_m > 0.0) {
    // Under the odometry's walk: generalised least squares from the plain fit, the rows
    // [d/dphi, d/doffset | residual] whitened by the walk along the normal (whiten_walk; each
    // residual moves with n . dx_k), and the normal's error the GLS one.
    const double w = options.track_fusion_walk_per_sqrt_m;
    const Eigen::MatrixXd sensitivity = nrm.transpose().replicate(static_cast<Eigen::Index>(n), 1);
    const std::vector<double> steps = detail::path_steps<2>(radar_xy);  // once, for every iteration
    auto whitened = [&](double at_phi, double at_offset) {
      const Vec2 nr(std::cos(at_phi), std::sin(at_phi)), t(-std::sin(at_phi), std::cos(at_phi));
      Eigen::MatrixXd rows(static_cast<Eigen::Index>(n), 3);
      for (std::size_t k = 0; k < n; ++k) {
        const Vec2 y = radar_xy[k] - mean;
        rows.row(static_cast<Eigen::Index>(k)) << -t.dot(y), 1.0, at_offset - nr.dot(y) - range_m[k];
      }
      detail::whiten_walk(steps, sensitivity, detail::kBearingFitRangeSigma_m, w, rows);
      return rows;
    };
    Eigen::MatrixXd rows = whitened(phi, offset);
    double gls_cost = rows.col(2).squaredNorm();
    for (int it = 0; it < kMaxIterations; ++it) {
      const Eigen::Matrix2d H = rows.leftCols(2).transpose() * rows.leftCols(2);
      const Eigen::Vector2d step = -H.ldlt().solve(rows.leftCols(2).transpose() * rows.col(2));
      if (!step.allFinite()) break;
      const Eigen::MatrixXd next = whitened(phi + step(0), offset + step(1));
      const double next_cost = next.col(2).squaredNorm();
      if (!(next_cost < gls_cost)) break;
      phi += step(0);
      offset += step(1);
      rows = next;
      const bool done = std::abs(step(0)) < kStepTolerance_rad || gls_cost - next_cost <= 1e-12 * gls_cost;
      gls_cost = next_cost;
      if (done) break;
    }
    const Vec2 gls_normal(std::cos(phi), std::sin(phi));
    for (const Vec2& x : radar_xy)
      if (offset - gls_normal.dot(x - mean) <= 0.0) return std::nullopt;
    const Eigen::Matrix2d H = rows.leftCols(2).transpose() * rows.leftCols(2);
    const Eigen::Matrix2d cov = H.inverse();
    if (!cov.allFinite() || !(cov(0, 0) > 0.0)) return std::nullopt;
    const double scale = std::max(std::sqrt(gls_cost / dof), detail::kBearingFitRangeSigma_m);
    out.normal_xy = gls_normal;
    out.offset_m = offset + gls_normal.dot(mean);
    out.normal_sigma_rad = scale * std::sqrt(cov(0, 0));
  }
  out.rms_m = rms;
  out.n = static_cast<int>(n);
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
  track.fit = fit_track_point(track.radar_xy, track.range_m, initial, options_, track.bearings);
  if (!options_.track_fusion_walls) {
    track.wall.reset();
    return;
  }
  // A wall, its normal started from the last wall fit or the direction towards the round fit or
  // the round fit's start (the last round fit, or the detections' own points).
  Vec2 normal = Vec2::Zero();
  if (track.wall) {
    normal = track.wall->normal_xy;
  } else {
    Vec2 from = Vec2::Zero();
    for (const Vec2& x : track.radar_xy) from += x;
    from /= static_cast<double>(track.radar_xy.size());
    normal = (track.fit ? track.fit->centre_xy : initial) - from;
  }
  track.wall = fit_track_wall(track.radar_xy, track.range_m, normal, options_);
  // A point standing in for a failed radius fit is what a reflector near the line of travel
  // leaves (its aspect barely turns); abeam, a failed radius fit is a wall's or a panel's.
  const bool stand_in = track.fit && track.fit->radius_failed;
  if (stand_in && !near_line_of_travel(track.radar_xy, track.fit->centre_xy)) track.fit.reset();
  // A wall needs a track long enough to tell it from a point, unless it competes with the point
  // that stands in (near the line of travel neither is told from the other by its aperture,
  // only by its residuals: a panel across the path, tilted, slides its specular point).
  if (track.wall && !(track.fit && stand_in) && !told_from_a_point(track.radar_xy, *track.wall)) track.wall.reset();
  // The ranges' slopes are measured too, by the detections' ratios: a model whose slopes they
  // refute (a wall's constant ratio against ratios that turn, a circle whose radius absorbed a
  // second reflector's ranges) is no explanation, however well it fits the ranges.
  if (track.fit && !ratios_agree(track, [&](const Vec2& x) { return Vec2(track.fit->centre_xy - x); }))
    track.fit.reset();
  if (track.wall && !ratios_agree(track, [&](const Vec2&) { return track.wall->normal_xy; })) track.wall.reset();
  // Both explain the ranges: the better by Akaike's criterion (a radius is a third parameter).
  if (track.fit && track.wall) {
    const double n = static_cast<double>(track.range_m.size());
    auto aic = [n](double rms_m, int parameters) {
      return n * std::log(std::max(rms_m * rms_m, 1e-30)) + 2.0 * parameters;
    };
    if (aic(track.wall->rms_m, 2) < aic(track.fit->rms_m, track.fit->radius_m > 0.0 ? 3 : 2))
      track.fit.reset();
    else
      track.wall.reset();
  }
}

FusedDetection TrackFusion::place(const Track& track, const Detection& d) const {
  FusedDetection out;
  out.detection = d;
  out.side = track.side;
  out.cross_range_sigma_m = own_cross_range_sigma_m(d);
  const Vec3 vh(d.v_dir_world.x(), d.v_dir_world.y(), 0.0);
  if ((!track.fit && !track.wall) || vh.norm() < 1e-9) return out;
  // The bearing u the fit gives from this detection's radar position and its cross-range error.
  Vec2 u;
  double sigma = 0.0;
  if (track.fit) {
    const TrackPointFit& f = *track.fit;
    const Vec2 to_centre = f.centre_xy - d.p_world_radar.head<2>();
    const double dist = to_centre.norm();
    if (dist < 1e-6) return out;
    u = to_centre / dist;
    const Vec2 u_perp(-u.y(), u.x());
    sigma = d.range_m / dist * std::sqrt(std::max(0.0, u_perp.dot(f.cov_xy * u_perp)));
  } else {
    u = track.wall->normal_xy;
    sigma = d.range_m * track.wall->normal_sigma_rad;
  }
  const Vec2 v = vh.head<2>().normalized();
  const double cross = v.x() * u.y() - v.y() * u.x();  // > 0: left of the path
  const bool same_side = cross * static_cast<double>(track.side) >= -1e-3;
  const Vec3 b3 = d.q_world_radar * Vec3::UnitX();
  const Vec2 b = Vec2(b3.x(), b3.y()).normalized();
  const bool in_fov = std::acos(std::clamp(u.dot(b), -1.0, 1.0)) <= options_.fov_azimuth_deg * M_PI / 180.0;
  const double gate = options_.max_cross_range_sigma_m > 0.0 ? options_.max_cross_range_sigma_m : 1e300;
  if (!same_side || !in_fov || !(sigma < out.cross_range_sigma_m)) return out;
  if (sigma > gate) {
    out.spread = spread_about_bearing(d, u, sigma, track.side, options_);
    return out;
  }
  out.p_world = Vec3(d.p_world_radar + d.range_m * Vec3(u.x(), u.y(), 0.0));
  out.cross_range_sigma_m = sigma;
  out.by_wall = !track.fit;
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
      if (!f.p_world && !f.spread.empty()) weigh_track_spread(f.spread, track.spread);
      out.push_back(std::move(f));
    } else {
      still.push_back(w);
    }
  }
  track.waiting = std::move(still);
  return out;
}

void TrackFusion::add(Track& track, const Detection& d) {
  track.waiting.push_back({d, track.pushed++});
  if (bearing_model_)
    if (const std::optional<DoaBearing> b = doa_bearing(d, *bearing_model_)) track.bearings.push_back(*b);
  track.radar_xy.push_back(d.p_world_radar.head<2>());
  track.range_m.push_back(d.range_m);
  const std::optional<RatioSighting> r = ratio_sighting(d);
  track.ratios.push_back(r ? *r : RatioSighting{Vec2::Zero(), d.ratio, 1.0, 0.0});  // zero: no travel, not judged
  if (const std::optional<Vec3> p = own_planar_point(d, track.side)) {
    const double s = std::max(own_cross_range_sigma_m(d), 1e-3);
    track.own_xy.push_back(p->head<2>());
    track.own_w.push_back(std::isfinite(s) ? 1.0 / (s * s) : 0.0);
  }
  if (track.radar_xy.size() > kMaxSightings) {
    const std::size_t drop = kMaxSightings / 4;
    drop_oldest(track.radar_xy, drop);
    drop_oldest(track.range_m, drop);
    drop_oldest(track.ratios, drop);
    drop_oldest(track.own_xy, drop);
    drop_oldest(track.own_w, drop);
    if (track.bearings.size() > kMaxSightings) drop_oldest(track.bearings, drop);
  }
}

bool TrackFusion::misfit(const Track& track, const Detection& d) const {
  const Vec2 x = d.p_world_radar.head<2>();
  double predicted = 0.0, rms = 0.0;
  if (track.fit) {
    predicted = (track.fit->centre_xy - x).norm() - track.fit->radius_m;
    rms = track.fit->rms_m;
  } else if (track.wall) {
    predicted = track.wall->offset_m - track.wall->normal_xy.dot(x);
    rms = track.wall->rms_m;
  } else {
    return false;
  }
  if (std::abs(d.range_m - predicted) > std::max(kSplitSigmas * rms, kSplitMin_m)) return true;
  const std::optional<RatioSighting> r = ratio_sighting(d);
  if (!r) return false;
  const std::optional<double> z = ratio_z(*r, track.fit ? Vec2(track.fit->centre_xy - x) : track.wall->normal_xy);
  return z && std::abs(*z) > kSplitSigmas;
}

template <typename Towards>
bool TrackFusion::ratios_agree(const Track& track, Towards towards) {
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 0; k < track.ratios.size() && k < track.radar_xy.size(); ++k) {
    if (const std::optional<double> z = ratio_z(track.ratios[k], towards(track.radar_xy[k]))) {
      sum += *z * *z;
      ++n;
    }
  }
  return n == 0 || std::sqrt(sum / n) <= kModelRatioSigmas;
}

std::optional<TrackFusion::RatioSighting> TrackFusion::ratio_sighting(const Detection& d) {
  const Vec2 v = d.v_dir_world.head<2>();
  if (v.norm() < 1e-9) return std::nullopt;
  const double sigma = std::sqrt(d.ratio_sigma * d.ratio_sigma + d.odometry_ratio_sigma * d.odometry_ratio_sigma +
                                 kSplitRatioFloor * kSplitRatioFloor);
  return RatioSighting{v.normalized(), d.ratio, sigma, d.direction_sigma_rad};
}

std::optional<double> TrackFusion::ratio_z(const RatioSighting& r, const Vec2& towards_xy) {
  if (towards_xy.norm() < 1e-9 || r.v_dir_xy.norm() < 0.5) return std::nullopt;
  const double predicted = towards_xy.normalized().dot(r.v_dir_xy);  // -d(range)/d(mileage)
  const double sine = std::sqrt(std::max(0.0, 1.0 - predicted * predicted));
  const double sigma = std::hypot(r.sigma, sine * r.direction_sigma_rad);
  return (r.ratio - predicted) / sigma;
}

std::vector<FusedDetection> TrackFusion::push(const Detection& d, int side) {
  Track& track = tracks_[d.track_id];
  if (track.side != side) {
    // A side change (a forward2d track that decided after some of it was mapped) starts afresh.
    track = Track{};
    track.side = side;
  }
  if (misfit(track, d)) {
    // Held out of the fit: an outlier, or the first of a run where the peaks the track followed
    // now belong to another reflector (two peaks crossed). A run of kSplitRun starts a segment
    // of its own; what came before is placed by its own fit.
    track.held.push_back(d);
    if (track.held.size() < kSplitRun) return {};
    std::vector<FusedDetection> out = release(track, true);
    Track next;
    next.side = side;
    next.pushed = track.pushed;
    for (const Detection& h : track.held) add(next, h);
    track = std::move(next);
    return out;
  }
  // The held ones were outliers: mapped by the fit's bearing, kept out of its sightings.
  for (const Detection& h : track.held) track.waiting.push_back({h, track.pushed++});
  track.held.clear();
  add(track, d);
  if (track.radar_xy.size() < static_cast<std::size_t>(options_.track_fusion_min_detections)) return {};
  refit(track);
  return release(track, false);
}

std::vector<FusedDetection> TrackFusion::end_track(long track_id) {
  auto it = tracks_.find(track_id);
  if (it == tracks_.end()) return {};
  Track& track = it->second;
  for (const Detection& h : track.held) track.waiting.push_back({h, track.pushed++});
  track.held.clear();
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
