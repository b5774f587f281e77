#include "octo_server/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cone_projection/sample_split.hpp"
#include "cone_projection/side2d.hpp"
#include "cone_projection/side_choice.hpp"

namespace omni {

MappingPipeline::MappingPipeline(const AppConfig& config, RadarMap& map)
    : config_(config),
      map_(map),
      T_base_radar_(config.mount.T_base_radar()),
      binner_(config.doppler),
      estimator_(config.doppler, config.radar),
      interference_(config.doppler.interference) {
  const AngleCompensation& table = config.doppler.angle_compensation;
  if (table.azimuth_deg.size() != table.factor.size() ||
      !std::is_sorted(table.azimuth_deg.begin(), table.azimuth_deg.end()))
    throw std::invalid_argument(
        "doppler.angle_compensation: azimuth_deg must ascend and have as many entries as factor");
  const GeometryMode mode = config.geometry.mode;
  if (mode != GeometryMode::Side2d && mode != GeometryMode::Forward2d) {
    throw std::invalid_argument(
        "geometry.mode: only 'side2d' and 'forward2d' are mapped by this build (ring3d and "
        "two_sensor3d are not available yet)");
  }
}

void MappingPipeline::process(const Frame& frame) {
  ++stats_.frames;
  const int first_bin = frame.profile.bin_m > 0.0
                            ? static_cast<int>(std::ceil(config_.doppler.d_mute_m / frame.profile.bin_m))
                            : 0;
  if (interference_.flag(frame.profile, first_bin)) {
    ++stats_.interfered_sweeps;
    return;
  }
  const Iso3 T_world_radar = frame.T_world_base * T_base_radar_;
  if (auto line = binner_.push(frame.stamp_s, T_world_radar, frame.profile)) map_line(std::move(*line));
}

void MappingPipeline::finish() {
  if (auto line = binner_.flush()) map_line(std::move(*line));
}

double MappingPipeline::angle_factor(const Detection& d, const Vec3& p_world) const {
  const AngleCompensation& table = config_.doppler.angle_compensation;
  if (table.azimuth_deg.empty()) return 1.0;
  const Vec3 p_radar = d.q_world_radar.conjugate() * (p_world - d.p_world_radar);
  const double azimuth_deg = std::atan2(p_radar.y(), p_radar.x()) * 180.0 / M_PI;
  // The map takes the peak's centre, where the window w(x, f_a) of eq. 4.12 equals f_a.
  return angle_window(d.range_m, d.range_m, d.fwhm_m, table.factor_at(azimuth_deg));
}

void MappingPipeline::count_reject(ProjectionReject reject) {
  switch (reject) {
    case ProjectionReject::OutsideFov: ++stats_.rejected_fov; break;
    case ProjectionReject::AmbiguousSide: ++stats_.rejected_side; break;
    case ProjectionReject::NoMotion: ++stats_.rejected_motion; break;
    case ProjectionReject::None: break;
  }
}

std::vector<WeightedPoint> MappingPipeline::project(const Detection& d) {
  std::vector<WeightedPoint> points;
  auto add = [&](const Side2dResult& r, double weight) {
    if (r.p_world) points.push_back({*r.p_world, weight});
    return r.reject;
  };
  if (config_.geometry.mode == GeometryMode::Side2d) {
    count_reject(add(project_side2d(d, config_.geometry), 1.0));
    return points;
  }
  // forward2d: the side of the path from the DOA.
  const PathSide side = choose_side(d, config_.geometry.side_min_separation_deg);
  if (side != PathSide::Unknown) {
    ++(side == PathSide::Left ? stats_.side_left : stats_.side_right);
    count_reject(add(project_planar(d, static_cast<int>(side), config_.geometry), 1.0));
    return points;
  }
  ++stats_.side_unknown;
  if (config_.geometry.unknown_side == UnknownSide::Skip) {
    ++stats_.rejected_side;
    return points;
  }
  const ProjectionReject left = add(project_planar(d, 1, config_.geometry), 0.5);
  const ProjectionReject right = add(project_planar(d, -1, config_.geometry), 0.5);
  if (points.empty()) count_reject(left != ProjectionReject::None ? left : right);
  return points;
}

void MappingPipeline::map_line(RangeLine line) {
  if (observer_) observer_->on_line(line);
  const std::vector<Detection> detections = estimator_.push(line);
  stats_.detections += static_cast<long>(detections.size());
  const double resolution_m = config_.map.resolution_m;
  for (const Detection& d : detections) {
    const std::vector<WeightedPoint> points = project(d);
    if (observer_) observer_->on_detection(d, points.empty() ? std::nullopt : std::optional<Vec3>(points.front().p_world));
    if (points.empty()) continue;
    ++stats_.mapped;
    for (const WeightedPoint& p : points) {
      const float intensity = static_cast<float>(d.height * angle_factor(d, p.p_world));
      for (const WeightedPoint& wp : split_sample_xy(p.p_world, resolution_m)) {
        if (wp.weight <= 0.0) continue;
        map_.add_evidence(wp.p_world, p.weight * wp.weight, intensity);
        ++stats_.voxel_updates;
      }
    }
  }
}

PipelineStats MappingPipeline::stats() const {
  PipelineStats s = stats_;
  s.doppler = estimator_.stats();
  return s;
}

}  // namespace omni
