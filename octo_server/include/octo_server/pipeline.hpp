#pragma once
// The mapping pipeline: frames -> binned range lines -> peak-gradient detections -> reprojected
// points -> log-odds evidence in the map. Incremental: only past and present sweeps are used.

#include <optional>
#include <vector>

#include "doppler/binning.hpp"
#include "doppler/peak_gradient.hpp"
#include "octo_server/app_config.hpp"
#include "octo_server/radar_map.hpp"

namespace omni {

struct PipelineStats {
  long frames = 0;
  long detections = 0;       // matched peaks with |v_D / v_R| <= 1
  long mapped = 0;           // detections projected into the map
  long rejected_fov = 0;     // projected outside the azimuth field of view
  long rejected_side = 0;    // side could not be decided (boresight along the velocity)
  long rejected_motion = 0;  // no horizontal radar motion
  long voxel_updates = 0;
  PeakGradientStats doppler;
};

// Optional listener for intermediate results (figures, debugging). Called synchronously from
// process()/finish(); must not throw.
class PipelineObserver {
 public:
  virtual ~PipelineObserver() = default;
  // A finished range line (binned sweeps), before peak detection.
  virtual void on_line(const RangeLine& line) = 0;
  // A detection and where it was mapped (nullopt when the projection rejected it).
  virtual void on_detection(const Detection& detection, const std::optional<Vec3>& p_world) = 0;
};

class MappingPipeline {
 public:
  // Throws std::invalid_argument naming the key when the configuration asks for a geometry
  // this build does not map yet.
  MappingPipeline(const AppConfig& config, RadarMap& map);

  // Feeds one sweep with its robot pose.
  void process(const Frame& frame);
  // Flushes the partially filled last bin into the map.
  void finish();

  PipelineStats stats() const;

  // Registers a listener (not owned; nullptr to remove).
  void set_observer(PipelineObserver* observer) { observer_ = observer; }

 private:
  void map_line(RangeLine line);

  AppConfig config_;
  RadarMap& map_;
  Iso3 T_base_radar_;
  SweepBinner binner_;
  PeakGradientEstimator estimator_;
  PipelineStats stats_;
  PipelineObserver* observer_ = nullptr;
};

}  // namespace omni
