#include "octo_server/pipeline/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "cone_projection/bearing_spread.hpp"
#include "cone_projection/forward2d.hpp"
#include "cone_projection/ring3d.hpp"
#include "cone_projection/sample_split.hpp"
#include "cone_projection/side2d.hpp"
#include "cone_projection/side_choice.hpp"
#include "cone_projection/two_sensor3d.hpp"
#include "doppler/tracks.hpp"

namespace omni {
namespace {

// A pending batch of the other radar older than this is not paired (it is counted unpaired).
constexpr double kMaxPairAgeS = 1.0;
// forward2d: a track still undecided after this many detections has its waiting ones mapped as
// undecided (bounded memory on long live runs); it may still decide for the later ones.
constexpr std::size_t kMaxPendingPerTrack = 4096;

void add_stats(PeakGradientStats& sum, const PeakGradientStats& s) {
  sum.lines += s.lines;
  sum.peaks += s.peaks;
  sum.matched += s.matched;
  sum.tracks += s.tracks;
  sum.rejected_ratio += s.rejected_ratio;
  sum.edge_ratio += s.edge_ratio;
  sum.rejected_fit += s.rejected_fit;
  sum.dynamic_tracks += s.dynamic_tracks;
  sum.suppressed_dynamic += s.suppressed_dynamic;
  sum.doa_known += s.doa_known;
  sum.skipped_still += s.skipped_still;
}

// The DOA angles of a detection in its sensor frame. Rx2 measures the direction cosine towards
// +y, sin(az) cos(el); with Rx3's elevation the azimuth follows exactly, without it the cosine
// stands in for the azimuth (the fan beam keeps the elevation small).
DoaObservation doa_of(const Detection& d) {
  DoaObservation o;
  o.elevation_rad = d.doa_elevation_rad;
  if (d.doa_theta_rad) {
    const double c = o.elevation_rad ? std::cos(*o.elevation_rad) : 1.0;
    o.azimuth_rad = c > 1e-6 ? std::asin(std::clamp(std::sin(*d.doa_theta_rad) / c, -1.0, 1.0)) : 0.0;
  }
  return o;
}

// The DOA's error model (cone_projection/side_choice.hpp) of these radar, Doppler and geometry options.
SideEvidenceModel side_evidence_model(const PipelineOptions& options) {
  const ProjectionOptions& g = options.geometry;
  SideEvidenceModel model;
  model.phase_to_sine = options.radar.wavelength_m() / (2.0 * M_PI * options.radar.rx_spacing_m);
  model.window_points = window_points(options.doppler);
  model.floor_deg = g.side_doa_sigma_deg;
  model.tolerance_deg = g.doa_tolerance_deg;
  model.max_abs = 0.25 * g.side_decision_llr;
  return model;
}

// ring3d: a detection whose track's fit placed it, with its cone angle from that fit. On a level
// straight pass a reflector's ranges are a point's in the plane of the path at its ring's radius,
// sqrt((s - s_c)^2 + rho^2): the track's planar fit knows the ring (its place along the path and
// its radius) far better than one detection's v_D / v_R, whose v_R carries the odometry's noise.
Detection with_fitted_cone_angle(const FusedDetection& f) {
  Detection d = f.detection;
  const Vec2 u = (f.p_world->head<2>() - d.p_world_radar.head<2>()).normalized();
  const Vec2 v = d.v_dir_world.head<2>().normalized();
  d.ratio = std::clamp(u.dot(v), -1.0, 1.0);
  const double sin_alpha = std::sqrt(std::max(0.0, 1.0 - d.ratio * d.ratio));
  d.ratio_sigma = d.range_m > 0.0 ? f.cross_range_sigma_m * sin_alpha / d.range_m : d.ratio_sigma;
  return d;
}

// The geometry's options with the odometry's walk told to the track, side-vote and pair fits
// (one statement of it: doppler.odometry_noise_per_sqrt_m).
ProjectionOptions with_odometry_walk(const PipelineOptions& options) {
  ProjectionOptions o = options.geometry;
  o.track_fusion_walk_per_sqrt_m = options.doppler.odometry_noise_per_sqrt_m;
  return o;
}

bool is_3d(GeometryMode mode) {
  return mode == GeometryMode::Ring3d || mode == GeometryMode::TwoSensor3d;
}

}  // namespace

MappingPipeline::MappingPipeline(const PipelineOptions& options, RadarMap& map)
    : options_(options), map_(map), pair_fusion_(with_odometry_walk(options)) {
  const AngleCompensation& table = options.doppler.angle_compensation;
  if (table.azimuth_deg.size() != table.factor.size() ||
      !std::is_sorted(table.azimuth_deg.begin(), table.azimuth_deg.end()))
    throw std::invalid_argument(
        "doppler.angle_compensation: azimuth_deg must ascend and have as many entries as factor");
  for (const RadarMount& mount : options.mounts) {
    chains_.push_back(SensorChain{mount.T_base_radar(), SweepBinner(options.doppler),
                                  PeakGradientEstimator(options.doppler, options.radar),
                                  InterferenceGuard(options.doppler.interference), std::nullopt, std::nullopt});
    // ring3d fits no walls: its wall tracks keep their own cone angles (docs/quality.md, session 9).
    ProjectionOptions fusion_options = with_odometry_walk(options);
    // Every geometry's track fits weigh their ranges by the odometry's walk (whiten_walk: the
    // walk moves the sightings in the plane, as it moves ring3d's rings along and off the pass);
    // the planar ones also take the DOA bearings, which ring3d's rings (a place at the ring's
    // radius in the plane of the pass) do not describe.
    const bool ring = options.geometry.mode == GeometryMode::Ring3d;
    if (ring) fusion_options.track_fusion_walls = false;
    chains_.back().fusion =
        ring ? TrackFusion(fusion_options) : TrackFusion(fusion_options, side_evidence_model(options));
  }
  if (pass_alignment_applies(options.geometry)) {
    PassAlignmentOptions a;
    a.translation_noise_per_sqrt_m = options.doppler.odometry_noise_per_sqrt_m;
    a.yaw_noise_deg_per_sqrt_m = options.geometry.pass_alignment_yaw_noise_deg_per_sqrt_m;
    a.gate_m = options.geometry.pass_alignment_gate_m;
    a.max_fit_sigma_m = options.geometry.pass_alignment_max_fit_sigma_m;
    a.fit_sigma_floor_m = options.geometry.pass_alignment_fit_sigma_floor_m;
    alignment_.emplace(a);
    pair_fusion_.report_fits(true);
  }
}

void MappingPipeline::process(const Frame& frame) {
  if (frame.sensor_index < 0 || static_cast<std::size_t>(frame.sensor_index) >= chains_.size())
    throw std::invalid_argument("frame of radar " + std::to_string(frame.sensor_index) + " but geometry.mode " +
                                "configures " + std::to_string(chains_.size()) + " radar(s)");
  ++stats_.frames;
  if (alignment_) alignment_->advance(frame.T_world_base.translation().head<2>());
  const std::size_t sensor = static_cast<std::size_t>(frame.sensor_index);
  SensorChain& chain = chains_[sensor];
  const int first_bin =
      frame.profile.bin_m > 0.0 ? static_cast<int>(std::ceil(options_.doppler.d_mute_m / frame.profile.bin_m)) : 0;
  if (chain.interference.flag(frame.profile, first_bin)) {
    ++stats_.interfered_sweeps;
    return;
  }
  const Iso3 T_world_radar = frame.T_world_base * chain.T_base_radar;
  if (auto line = chain.binner.push(frame.stamp_s, T_world_radar, frame.profile)) map_line(sensor, std::move(*line));
}

void MappingPipeline::finish() {
  for (std::size_t s = 0; s < chains_.size(); ++s)
    if (auto line = chains_[s].binner.flush()) map_line(s, std::move(*line));
  for (SensorChain& chain : chains_) {
    for (auto& [id, track] : chain.track_sides)
      if (!track.pending.empty()) flush_undecided(chain, track);
    chain.track_sides.clear();
    map_fused(chain.fusion.flush());
  }
  for (auto& pending : pending_) {
    if (pending) stats_.two_sensor_unpaired += static_cast<long>(pending->detections.size());
    pending.reset();
  }
  map_fused_pairs(pair_fusion_.flush());
  if (alignment_) observe_pair_fits();
}

void MappingPipeline::observe_pair_fits() {
  for (const PairFit& f : pair_fusion_.take_fits()) {
    if (!f.same_from_anywhere) continue;  // no landmark: its place depends on the side it is seen from
    const Eigen::Matrix2d cov = f.cov.topLeftCorner<2, 2>();
    if (alignment_->observe({f.track_a, f.track_b}, f.centre.head<2>(), cov, f.final)) ++stats_.pass_alignment_matches;
  }
}

Detection MappingPipeline::in_map_frame(const Detection& d) const {
  if (!alignment_) return d;
  Detection out = d;
  out.p_world_radar = alignment_->to_map(d.p_world_radar);
  out.q_world_radar = in_map_frame(d.q_world_radar);
  out.v_dir_world = alignment_->rotation_q() * d.v_dir_world;
  return out;
}

double MappingPipeline::angle_factor(const Detection& d, const Vec3& p_world) const {
  const AngleCompensation& table = options_.doppler.angle_compensation;
  if (table.azimuth_deg.empty()) return 1.0;
  const Vec3 p_radar = d.q_world_radar.conjugate() * (p_world - d.p_world_radar);
  const double azimuth_deg = std::atan2(p_radar.y(), p_radar.x()) * 180.0 / M_PI;
  // The map takes the peak's centre, where the window w(x, f_a) of eq. 4.12 equals f_a.
  return angle_window(d.range_m, d.range_m, d.fwhm_m, table.factor_at(azimuth_deg));
}

void MappingPipeline::count_reject(ProjectionReject reject) {
  switch (reject) {
    case ProjectionReject::OutsideFov:
      ++stats_.rejected_fov;
      break;
    case ProjectionReject::AmbiguousSide:
      ++stats_.rejected_side;
      break;
    case ProjectionReject::NoMotion:
      ++stats_.rejected_motion;
      break;
    case ProjectionReject::Uncertain:
      ++stats_.rejected_uncertain;
      break;
    case ProjectionReject::None:
      break;
  }
}

std::vector<WeightedPoint> MappingPipeline::project_planar_mode(const Detection& d) {
  if (options_.geometry.mode == GeometryMode::Side2d) {
    const Side2dResult r = project_side2d(d, options_.geometry);
    count_reject(r.reject);
    if (!r.p_world) return {};
    return {{*r.p_world, 1.0}};
  }
  // forward2d: the side of the path from this detection's DOA (side_decision detection).
  const PathSide side = choose_side(d, options_.geometry.side_min_separation_deg);
  if (side == PathSide::Left) ++stats_.side_left;
  if (side == PathSide::Right) ++stats_.side_right;
  if (side == PathSide::Unknown) ++stats_.side_unknown;
  const std::optional<double> mismatch = doa_mismatch_rad(d, side);
  if (mismatch && *mismatch > options_.geometry.doa_tolerance_deg * M_PI / 180.0) {
    ++stats_.rejected_doa;
    return {};
  }
  Forward2dResult r = project_forward2d(d, side, options_.geometry);
  count_reject(r.reject);
  if (r.spread && !r.points.empty()) ++stats_.spread_uncertain;
  return std::move(r.points);
}

void MappingPipeline::add_points(const Detection& d_odom, const std::vector<WeightedPoint>& points_odom,
                                 const std::optional<Vec3>& also_seen_from_odom) {
  // Into the map frame (geometry.pass_alignment); without the alignment the frames are one.
  std::optional<Detection> d_moved;
  std::vector<WeightedPoint> points_moved;
  std::optional<Vec3> also_seen_from = also_seen_from_odom;
  if (alignment_) {
    d_moved = in_map_frame(d_odom);
    points_moved = points_odom;
    for (WeightedPoint& p : points_moved) p.p_world = in_map_frame(p.p_world);
    if (also_seen_from) also_seen_from = in_map_frame(*also_seen_from);
  }
  const Detection& d = d_moved ? *d_moved : d_odom;
  const std::vector<WeightedPoint>& points = alignment_ ? points_moved : points_odom;
  if (observer_)
    observer_->on_detection(d, points.empty() ? std::nullopt : std::optional<Vec3>(points.front().p_world));
  if (points.empty()) return;
  ++stats_.mapped;
  const double resolution_m = options_.map.resolution_m;
  for (const WeightedPoint& p : points) {
    const float intensity = static_cast<float>(d.height * angle_factor(d, p.p_world));
    for (const WeightedPoint& wp : split_sample_xy(p.p_world, resolution_m)) {
      if (wp.weight <= 0.0) continue;
      map_.add_evidence(wp.p_world, p.weight * wp.weight, intensity, p.p_world - d.p_world_radar);
      if (also_seen_from) map_.add_hit_view(wp.p_world, p.p_world - *also_seen_from);
      ++stats_.voxel_updates;
    }
  }
}

void MappingPipeline::map_ring(const Detection& d_odom) {
  std::optional<Detection> d_moved;
  if (alignment_) d_moved = in_map_frame(d_odom);
  const Detection& d = d_moved ? *d_moved : d_odom;
  const double resolution_m = options_.map.resolution_m;
  const DoaObservation doa = doa_of(d);
  const Ring3dResult r = project_ring3d(d, options_.geometry, resolution_m, doa.azimuth_rad, doa.elevation_rad);
  count_reject(r.reject);
  if (r.voxels.empty()) {
    if (observer_) observer_->on_detection(d, std::nullopt);
    return;
  }
  // The reflector sits somewhere on the visible arc: one detection's hit is spread over the
  // voxels the arc crosses in proportion to the arc length inside each (weights sum to 1), so a
  // long, uninformative arc adds little anywhere. Rings from different radar positions meet at
  // the reflector and add up there; map.occupancy_thresh sets how many rings make a voxel
  // occupied, free space clears the rest.
  const WeightedVoxel* best = &r.voxels.front();
  ++stats_.mapped;
  for (const WeightedVoxel& v : r.voxels) {
    const Vec3 c = voxel_centre(v.key, resolution_m);
    map_.add_evidence(c, v.weight, static_cast<float>(d.height * angle_factor(d, c)), c - d.p_world_radar);
    ++stats_.voxel_updates;
    if (v.weight > best->weight) best = &v;
  }
  if (observer_) observer_->on_detection(d, voxel_centre(best->key, resolution_m));
}

void MappingPipeline::map_detections(const std::vector<Detection>& detections) {
  for (const Detection& d : detections) {
    if (options_.geometry.mode == GeometryMode::Ring3d)
      map_ring(d);
    else
      add_points(d, project_planar_mode(d));
  }
}

void MappingPipeline::map_forward_detection(SensorChain& chain, const Detection& d, int side_value,
                                            bool undecided_track) {
  const PathSide side = static_cast<PathSide>(side_value);
  if (side == PathSide::Left) ++stats_.side_left;
  if (side == PathSide::Right) ++stats_.side_right;
  if (side == PathSide::Unknown) ++stats_.side_unknown;
  if (undecided_track && side == PathSide::Unknown && options_.geometry.unknown_side == UnknownSide::Split) {
    const double offset_m = d.range_m * std::sqrt(std::max(0.0, 1.0 - d.ratio * d.ratio));
    if (offset_m > options_.geometry.undecided_split_max_offset_m) {
      count_reject(ProjectionReject::AmbiguousSide);
      if (observer_) observer_->on_detection(d, std::nullopt);
      return;
    }
  }
  const std::optional<double> mismatch = doa_mismatch_rad(d, side);
  if (mismatch && *mismatch > options_.geometry.doa_tolerance_deg * M_PI / 180.0) {
    ++stats_.rejected_doa;
    if (observer_) observer_->on_detection(d, std::nullopt);
    return;
  }
  if (options_.geometry.track_fusion && side != PathSide::Unknown) {
    map_fused(chain.fusion.push(d, side_value));
    return;
  }
  map_forward_own(d, side_value);
}

void MappingPipeline::map_forward_own(const Detection& d, int side_value) {
  Forward2dResult r = project_forward2d(d, static_cast<PathSide>(side_value), options_.geometry);
  count_reject(r.reject);
  if (r.spread && !r.points.empty()) ++stats_.spread_uncertain;
  add_points(d, r.points);
}

void MappingPipeline::map_own(const Detection& d) {
  if (options_.geometry.mode == GeometryMode::Ring3d)
    map_ring(d);
  else
    add_points(d, project_planar_mode(d));
}

void MappingPipeline::map_fused(const std::vector<FusedDetection>& fused) {
  for (const FusedDetection& f : fused) {
    if (!f.p_world && !f.spread.empty()) {
      ++stats_.spread_uncertain;
      add_points(f.detection, f.spread);
      continue;
    }
    if (!f.p_world) {
      if (options_.geometry.mode == GeometryMode::Forward2d)
        map_forward_own(f.detection, f.side);
      else
        map_own(f.detection);
      continue;
    }
    ++stats_.track_fused;
    if (f.by_wall) ++stats_.track_fused_walls;
    if (options_.geometry.mode == GeometryMode::Ring3d)
      map_ring(with_fitted_cone_angle(f));
    else
      add_points(f.detection, {{*f.p_world, 1.0}});
  }
}

void MappingPipeline::map_looking_tracks(SensorChain& chain, const std::vector<Detection>& detections) {
  const bool ring = options_.geometry.mode == GeometryMode::Ring3d;
  for (const Detection& d : detections) {
    const int side = looking_side(d.v_dir_world, d.q_world_radar, kMinSideAngleDeg);
    const Vec3& v = d.v_dir_world;
    const double horizontal = Vec2(v.x(), v.y()).norm();
    // ring3d: level travel only; the track's planar fit is the ring's (along-track place, radius) then.
    const bool fitted = side != 0 && horizontal > 1e-9 && (!ring || horizontal > 0.995 * v.norm());
    if (fitted)
      map_fused(chain.fusion.push(d, side));
    else
      map_own(d);  // rejected, and counted, as without fusion
  }
  for (long id : chain.estimator.ended_tracks()) map_fused(chain.fusion.end_track(id));
}

void MappingPipeline::flush_undecided(SensorChain& chain, TrackSide& track) {
  ++stats_.side_tracks_undecided;
  const bool split = options_.geometry.unknown_side == UnknownSide::Split;
  for (const Detection& d : track.pending) {
    if (split && options_.geometry.track_fusion && track.vote && track.vote->fit()) {
      // The track's fit knows where its reflector is but not on which side: on the path line.
      ++stats_.side_unknown;
      UndecidedPlacement placed = place_undecided(d, *track.vote->fit(), options_.geometry);
      count_reject(placed.reject);
      if (placed.spread) {
        ++stats_.spread_uncertain;
        weigh_track_spread(placed.points, track.spread);  // as a decided track's (TrackFusion)
      } else if (!placed.points.empty()) {
        ++stats_.track_fused;
      }
      add_points(d, placed.points);
      continue;
    }
    map_forward_detection(chain, d, static_cast<int>(PathSide::Unknown), true);
  }
  track.pending.clear();
  track.pending.shrink_to_fit();
}

void MappingPipeline::map_forward_tracks(SensorChain& chain, const std::vector<Detection>& detections) {
  const ProjectionOptions& g = options_.geometry;
  const SideEvidenceModel model = side_evidence_model(options_);
  for (const Detection& d : detections) {
    TrackSide& track = chain.track_sides[d.track_id];
    if (track.side == 0) {
      if (!track.vote) track.vote.emplace(with_odometry_walk(options_), model);  // its fit knows the walk too
      const double llr = track.vote->add(d);
      if (llr >= g.side_decision_llr) track.side = static_cast<int>(PathSide::Left);
      if (llr <= -g.side_decision_llr) track.side = static_cast<int>(PathSide::Right);
      if (track.side == 0) {
        track.pending.push_back(d);
        if (track.pending.size() >= kMaxPendingPerTrack) {
          flush_undecided(chain, track);
          --stats_.side_tracks_undecided;  // counted when it ends
        }
        continue;
      }
      ++stats_.side_tracks_decided;
      track.vote.reset();  // decided: its sightings are no longer needed
      for (const Detection& p : track.pending) map_forward_detection(chain, p, track.side);
      track.pending.clear();
      track.pending.shrink_to_fit();
    }
    map_forward_detection(chain, d, track.side);
  }
  for (long id : chain.estimator.ended_tracks()) {
    auto it = chain.track_sides.find(id);
    if (it != chain.track_sides.end()) {
      if (it->second.side == 0) flush_undecided(chain, it->second);
      chain.track_sides.erase(it);
    }
    map_fused(chain.fusion.end_track(id));
  }
}

void MappingPipeline::map_two_sensor(std::size_t sensor, std::vector<Detection> detections, double stamp_s) {
  const std::size_t other = 1 - sensor;
  std::optional<PendingBatch>& mine = pending_[sensor];
  std::optional<PendingBatch>& theirs = pending_[other];
  if (theirs && stamp_s - theirs->stamp_s > kMaxPairAgeS) {
    stats_.two_sensor_unpaired += static_cast<long>(theirs->detections.size());
    theirs.reset();
  }
  if (!theirs) {
    // Wait for the other radar's next line; an older batch of ours is superseded.
    if (mine) stats_.two_sensor_unpaired += static_cast<long>(mine->detections.size());
    mine = PendingBatch{stamp_s, std::move(detections)};
    return;
  }
  const std::vector<Detection>& a = sensor == 0 ? detections : theirs->detections;
  const std::vector<Detection>& b = sensor == 0 ? theirs->detections : detections;
  const std::vector<SensorPairing> pairs = associate_two_sensors(a, b, options_.geometry.two_sensor_gap_m);
  stats_.two_sensor_pairs += static_cast<long>(pairs.size());
  stats_.two_sensor_unpaired += static_cast<long>(a.size() + b.size() - 2 * pairs.size());
  for (const SensorPairing& pair : pairs) {
    const Detection& da = a[pair.index_a];
    const Detection& db = b[pair.index_b];
    TwoSensorResult r = intersect_two_sensors(da, db, options_.geometry, doa_of(da), doa_of(db));
    if (r.points.empty()) ++stats_.two_sensor_rejected;
    if (options_.geometry.track_fusion && !r.points.empty())
      map_fused_pairs(pair_fusion_.push(da, db, std::move(r.points)));
    else
      add_points(da, r.points, db.p_world_radar);
  }
  theirs.reset();
}

void MappingPipeline::map_fused_pairs(const std::vector<FusedPair>& pairs) {
  for (const FusedPair& f : pairs) {
    if (f.p_world) {
      ++stats_.track_fused;
      add_points(f.a, {{*f.p_world, 1.0}}, f.b.p_world_radar);
    } else {
      add_points(f.a, f.own, f.b.p_world_radar);
    }
  }
}

void MappingPipeline::map_free_space(SensorChain& chain, const RangeLine& line) {
  const ProjectionOptions& g = options_.geometry;
  // The line's pose in the map frame (the pass alignment's correction).
  const Vec3 p_radar = in_map_frame(line.p_world_radar);
  const Eigen::Quaterniond q_radar = in_map_frame(line.q_world_radar);
  const std::optional<Vec3> previous = chain.last_line_p_world;
  chain.last_line_p_world = p_radar;
  if (!g.free_space || !chain.estimator.last_line_moved() || line.bin_m <= 0.0) return;
  const int n_bins = static_cast<int>(line.magnitude.size());
  const double resolution_m = options_.map.resolution_m;
  if (!chain.stencil || chain.stencil->bin_m != line.bin_m || chain.stencil->n_bins != n_bins) {
    const bool shell = is_3d(g.mode);
    chain.stencil =
        build_free_space_stencil(shell ? FreeSpaceShape::Shell3d : FreeSpaceShape::Arc2d, resolution_m, line.bin_m,
                                 n_bins, options_.doppler.d_mute_m, g.free_space_fov_scale * g.fov_azimuth_deg,
                                 g.free_space_fov_scale * g.fov_elevation_deg,
                                 !shell               ? g.free_space_arc_step_voxels
                                 : g.free_space_solid ? std::numeric_limits<double>::max()  // only its bins and window
                                                      : g.free_space_shell_step_voxels);
  }
  std::optional<Vec3> keep_normal;
  if (g.mode == GeometryMode::Side2d) {
    // side2d maps one side of the path only; the other half of the arc stays unknown.
    if (!previous || (p_radar - *previous).norm() < 1e-9) return;
    const Vec3 v_dir = (p_radar - *previous).normalized();
    const int side = looking_side(v_dir, q_radar, kMinSideAngleDeg);
    keep_normal = side_half_plane_normal(v_dir, side);
    if (!keep_normal) return;
  }
  std::vector<bool> occupied =
      occupied_bins(chain.estimator.last_peaks(), n_bins, line.bin_m, g.free_space_peak_margin_m);
  if (g.free_space_extent == FreeSpaceExtent::FirstPeak) {
    const auto first = std::find(occupied.begin(), occupied.end(), true);
    std::fill(first, occupied.end(), true);
  }
  double weight = g.free_space_weight;
  if (g.free_space_every_lines > 1) {
    // The evidence of this line and the ones since the last update, placed at this line's pose.
    if (chain.free_space_lines == 0 || chain.free_space_occupied.size() != occupied.size()) {
      chain.free_space_occupied = occupied;
      chain.free_space_lines = 0;
    } else {
      for (std::size_t k = 0; k < occupied.size(); ++k)
        if (chain.free_space_occupied[k]) occupied[k] = true;
      chain.free_space_occupied = occupied;
    }
    if (++chain.free_space_lines < g.free_space_every_lines) return;
    weight *= chain.free_space_lines;
    chain.free_space_lines = 0;
  }
  Iso3 T_world_radar = Iso3::Identity();
  T_world_radar.linear() = q_radar.toRotationMatrix();
  T_world_radar.translation() = p_radar;
  std::size_t out_of_view = 0;
  if (g.free_space_solid && chain.stencil->shape == FreeSpaceShape::Shell3d) {
    // The whole free region, by blocks (RadarMap::add_free_region).
    struct Region : RadarMap::FreeRegion {
      explicit Region(FreeShellRegion s) : shell(std::move(s)) {}
      FreeShellRegion shell;
      Part classify(const Vec3& centre_world, double half_m) const override {
        return static_cast<Part>(shell.classify(centre_world, half_m));
      }
    };
    const Region region(FreeShellRegion(*chain.stencil, T_world_radar, occupied));
    if (region.shell.empty()) return;
    stats_.free_space_updates +=
        static_cast<long>(map_.add_free_region(region, weight, p_radar, g.free_space_boundary_voxels, &out_of_view));
    stats_.free_space_out_of_view += static_cast<long>(out_of_view);
    return;
  }
  // The line's misses as one batch: each voxel once, the tree walked once (RadarMap::add_misses).
  free_space_candidates(*chain.stencil, T_world_radar, occupied, keep_normal, miss_keys_);
  misses_.clear();
  for (const VoxelKey& key : miss_keys_) misses_.push_back({voxel_centre(key, resolution_m), weight});
  stats_.free_space_updates += static_cast<long>(map_.add_misses(misses_, p_radar, &out_of_view));
  stats_.free_space_out_of_view += static_cast<long>(out_of_view);
}

void MappingPipeline::map_line(std::size_t sensor, RangeLine line) {
  if (observer_) observer_->on_line(line);
  SensorChain& chain = chains_[sensor];
  std::vector<Detection> detections = chain.estimator.push(line);
  stats_.detections += static_cast<long>(detections.size());
  // Misses first: a voxel that this line both frees and hits (voxel edges) keeps the hit.
  map_free_space(chain, line);
  if (options_.geometry.mode == GeometryMode::TwoSensor3d) {
    map_two_sensor(sensor, std::move(detections), line.stamp_s);
    for (long id : chain.estimator.ended_tracks())
      map_fused_pairs(pair_fusion_.end_track(static_cast<int>(sensor), id));
    if (alignment_) observe_pair_fits();
    return;
  }
  if (options_.geometry.mode == GeometryMode::Forward2d && options_.geometry.side_decision == SideDecision::Track) {
    map_forward_tracks(chain, detections);
    return;
  }
  const bool looking = options_.geometry.mode == GeometryMode::Side2d || options_.geometry.mode == GeometryMode::Ring3d;
  if (looking && options_.geometry.track_fusion) {
    map_looking_tracks(chain, detections);
    return;
  }
  map_detections(detections);
}

PipelineStats MappingPipeline::stats() const {
  PipelineStats s = stats_;
  s.doppler = PeakGradientStats{};
  for (const SensorChain& c : chains_) add_stats(s.doppler, c.estimator.stats());
  if (alignment_) {
    s.pass_alignment_landmarks = alignment_->landmarks();
    s.pass_alignment_yaw_deg = alignment_->yaw_rad() * 180.0 / M_PI;
    s.pass_alignment_shift_m = alignment_->shift_m();
  }
  return s;
}

}  // namespace omni
