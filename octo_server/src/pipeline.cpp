#include "octo_server/pipeline.hpp"

#include <stdexcept>

#include "cone_projection/sample_split.hpp"
#include "cone_projection/side2d.hpp"

namespace omni {

MappingPipeline::MappingPipeline(const AppConfig& config, RadarMap& map)
    : config_(config),
      map_(map),
      T_base_radar_(config.mount.T_base_radar()),
      binner_(config.doppler),
      estimator_(config.doppler) {
  if (config.geometry.mode != GeometryMode::Side2d) {
    throw std::invalid_argument(
        "geometry.mode: only 'side2d' is mapped by this build (forward2d, ring3d and "
        "two_sensor3d are not available yet)");
  }
}

void MappingPipeline::process(const Frame& frame) {
  ++stats_.frames;
  const Iso3 T_world_radar = frame.T_world_base * T_base_radar_;
  if (auto line = binner_.push(frame.stamp_s, T_world_radar, frame.profile)) map_line(std::move(*line));
}

void MappingPipeline::finish() {
  if (auto line = binner_.flush()) map_line(std::move(*line));
}

void MappingPipeline::map_line(RangeLine line) {
  if (observer_) observer_->on_line(line);
  const std::vector<Detection> detections = estimator_.push(line);
  stats_.detections += static_cast<long>(detections.size());
  const double resolution_m = config_.map.resolution_m;
  for (const Detection& d : detections) {
    const Side2dResult r = project_side2d(d, config_.geometry);
    if (observer_) observer_->on_detection(d, r.p_world);
    switch (r.reject) {
      case ProjectionReject::OutsideFov: ++stats_.rejected_fov; continue;
      case ProjectionReject::AmbiguousSide: ++stats_.rejected_side; continue;
      case ProjectionReject::NoMotion: ++stats_.rejected_motion; continue;
      case ProjectionReject::None: break;
    }
    ++stats_.mapped;
    for (const WeightedPoint& wp : split_sample_xy(*r.p_world, resolution_m)) {
      if (wp.weight <= 0.0) continue;
      map_.add_evidence(wp.p_world, wp.weight, static_cast<float>(d.height));
      ++stats_.voxel_updates;
    }
  }
}

PipelineStats MappingPipeline::stats() const {
  PipelineStats s = stats_;
  s.doppler = estimator_.stats();
  return s;
}

}  // namespace omni
