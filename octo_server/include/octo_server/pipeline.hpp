#pragma once
// The mapping pipeline: frames -> binned range lines -> peak-gradient detections -> reprojected
// points -> log-odds evidence in the map. Incremental: only past and present sweeps are used.

#include <optional>
#include <vector>

#include "cone_projection/sample_split.hpp"
#include "cone_projection/side2d.hpp"
#include "doppler/binning.hpp"
#include "doppler/interference.hpp"
#include "doppler/peak_gradient.hpp"
#include "octo_server/app_config.hpp"
#include "octo_server/radar_map.hpp"

namespace omni {

struct PipelineStats {
  long frames = 0;
  long interfered_sweeps = 0;  // skipped: noise floor jumped (interference burst)
  long detections = 0;       // matched peaks with |v_D / v_R| <= 1
  long mapped = 0;           // detections projected into the map
  long rejected_fov = 0;     // projected outside the azimuth field of view
  long rejected_side = 0;    // side could not be decided (boresight along the velocity)
  long rejected_motion = 0;  // no horizontal radar motion
  long voxel_updates = 0;
  long side_left = 0, side_right = 0, side_unknown = 0;  // forward2d: sides from the DOA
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
  // World points (with evidence weights) of one detection for the configured geometry.
  std::vector<WeightedPoint> project(const Detection& detection);
  void count_reject(ProjectionReject reject);
  // Angle-sensitivity factor f_a for a detection mapped at p_world (1 without a table).
  double angle_factor(const Detection& detection, const Vec3& p_world) const;

  AppConfig config_;
  RadarMap& map_;
  Iso3 T_base_radar_;
  SweepBinner binner_;
  PeakGradientEstimator estimator_;
  InterferenceGuard interference_;
  PipelineStats stats_;
  PipelineObserver* observer_ = nullptr;
};

}  // namespace omni
