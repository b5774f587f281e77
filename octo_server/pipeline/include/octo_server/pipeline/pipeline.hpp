#pragma once
// The mapping pipeline: frames -> binned range lines -> peak-gradient detections -> reprojected
// points, arcs or intersections -> log-odds evidence in the map. One Doppler chain per radar
// (Frame::sensor_index); incremental: only past and present sweeps are used.

#include <array>
#include <map>
#include <optional>
#include <vector>

#include "cone_projection/free_space.hpp"
#include "cone_projection/options.hpp"
#include "cone_projection/pair_fusion.hpp"
#include "cone_projection/pass_alignment.hpp"
#include "cone_projection/sample_split.hpp"
#include "cone_projection/side2d.hpp"
#include "cone_projection/track_fusion.hpp"
#include "cone_projection/track_side.hpp"
#include "doppler/binning.hpp"
#include "doppler/interference.hpp"
#include "doppler/options.hpp"
#include "doppler/peak_gradient.hpp"
#include "octo_server/map/options.hpp"
#include "octo_server/map/radar_map.hpp"
#include "radar_io/core/mount.hpp"
#include "radar_io/core/types.hpp"

namespace omni {

// What the pipeline is configured with: the radar, the mount of every radar on the body
// (Frame::sensor_index order), and the options of the Doppler, projection and map stages.
struct PipelineOptions {
  RadarParams radar;
  std::vector<RadarMount> mounts;
  DopplerOptions doppler;
  ProjectionOptions geometry;
  MapOptions map;
};

struct PipelineStats {
  long frames = 0;
  long interfered_sweeps = 0;   // skipped: noise floor jumped (interference burst)
  long detections = 0;          // matched peaks with |v_D / v_R| <= 1
  long mapped = 0;              // detections projected into the map
  long rejected_fov = 0;        // projected outside the azimuth field of view
  long rejected_side = 0;       // side could not be decided (boresight along the velocity)
  long rejected_motion = 0;     // no horizontal radar motion
  long rejected_doa = 0;        // forward2d: Doppler angle and DOA bearing disagree (geometry.doa_tolerance_deg)
  long rejected_uncertain = 0;  // cross-range error too large (geometry.max_cross_range_sigma_m)
  long spread_uncertain = 0;    // forward2d: ... spread over their arc instead (geometry.spread_max_arc_m)
  long track_fused = 0;  // placed by their track's (two_sensor3d: track pair's) reflector fit (geometry.track_fusion)
  long track_fused_walls = 0;           // ... of those, by their track's wall fit (geometry.track_fusion_walls)
  long pass_alignment_matches = 0;      // geometry.pass_alignment: fits that re-observed a landmark
  long pass_alignment_landmarks = 0;    // ... landmarks made (fits of reflectors not seen before)
  double pass_alignment_yaw_deg = 0.0;  // ... the correction's yaw at the end (deg)
  double pass_alignment_shift_m = 0.0;  // ... and its shift at the body's last position (m)
  long voxel_updates = 0;               // hit updates
  long side_left = 0, side_right = 0, side_unknown = 0;  // forward2d: sides of the projected detections
  long side_tracks_decided = 0;     // forward2d, side_decision track: tracks whose DOA decided their side
  long side_tracks_undecided = 0;   // ... tracks that ended undecided (their detections split or skipped)
  long free_space_updates = 0;      // miss updates (geometry.free_space)
  long free_space_out_of_view = 0;  // misses not applied: outside a hit voxel's view cones (map.miss_view_cone_deg)
  long two_sensor_pairs = 0;        // two_sensor3d: associated detection pairs
  long two_sensor_unpaired = 0;     // two_sensor3d: detections without a partner (not mapped)
  long two_sensor_rejected = 0;     // two_sensor3d: pairs whose intersection was rejected
  PeakGradientStats doppler;        // summed over the radars
};

// Optional listener for intermediate results (figures, debugging). Called synchronously from
// process()/finish(); must not throw.
class PipelineObserver {
 public:
  virtual ~PipelineObserver() = default;
  // A finished range line (binned sweeps), before peak detection.
  virtual void on_line(const RangeLine& line) = 0;
  // A detection and where it was mapped (nullopt when the projection rejected it; for arcs the
  // arc's heaviest voxel).
  virtual void on_detection(const Detection& detection, const std::optional<Vec3>& p_world) = 0;
};

// Whether geometry.pass_alignment acts with these options (two_sensor3d only: its track pairs'
// fits are the landmarks).
inline bool pass_alignment_applies(const ProjectionOptions& geometry) {
  return geometry.pass_alignment && geometry.mode == GeometryMode::TwoSensor3d;
}

class MappingPipeline {
 public:
  // One chain per radar of options.mounts. Throws std::invalid_argument naming the key for an
  // inconsistent angle-compensation table.
  MappingPipeline(const PipelineOptions& options, RadarMap& map);

  // Feeds one sweep with its robot pose. Throws std::invalid_argument when the frame's
  // sensor_index has no configured radar.
  void process(const Frame& frame);
  // Flushes the partially filled last bins into the map.
  void finish();

  PipelineStats stats() const;

  // Registers a listener (not owned; nullptr to remove).
  void set_observer(PipelineObserver* observer) { observer_ = observer; }

 private:
  struct TrackSide {
    std::optional<TrackSideVote> vote;  // the side evidence so far (cone_projection/track_side.hpp)
    int side = 0;                       // PathSide once decided (0 = undecided)
    std::vector<Detection> pending;     // detections mapped when the track decides or ends
    long spread = 0;                    // undecided detections spread so far (the k-th weighs 1 / k)
  };
  struct SensorChain {
    Iso3 T_base_radar;
    SweepBinner binner;
    PeakGradientEstimator estimator;
    InterferenceGuard interference;
    std::optional<FreeSpaceStencil> stencil;
    std::optional<Vec3> last_line_p_world;  // for the travel direction of free space
    // geometry.free_space_every_lines: lines since the last free-space update and the union of
    // their occupied bins.
    int free_space_lines = 0;
    std::vector<bool> free_space_occupied;
    // forward2d, side_decision track: the side evidence of every live track (by track id) and
    // its detections waiting for the decision.
    std::map<long, TrackSide> track_sides;
    // side2d / forward2d, geometry.track_fusion: the live tracks' reflector fits.
    TrackFusion fusion{ProjectionOptions{}};
  };
  // two_sensor3d: the latest detections of one radar still waiting for the other's.
  struct PendingBatch {
    double stamp_s = 0.0;
    std::vector<Detection> detections;
  };

  void map_line(std::size_t sensor, RangeLine line);
  void map_free_space(SensorChain& chain, const RangeLine& line);
  void map_detections(const std::vector<Detection>& detections);
  // side2d, ring3d with geometry.track_fusion (a radar looking to one side): each detection
  // through its track's fit.
  void map_looking_tracks(SensorChain& chain, const std::vector<Detection>& detections);
  // Detections a TrackFusion released: at the fit's point (ring3d: with the fit's cone angle), or
  // projected on their own.
  void map_fused(const std::vector<FusedDetection>& fused);
  // One detection projected on its own, by the mode's projection (side2d, ring3d).
  void map_own(const Detection& d);
  // forward2d with side_decision track: side evidence per track, deferred detections.
  void map_forward_tracks(SensorChain& chain, const std::vector<Detection>& detections);
  void flush_undecided(SensorChain& chain, TrackSide& track);
  // forward2d: one detection on a known side (or Unknown: split / skip) into the map;
  // `undecided_track` applies geometry.undecided_split_max_offset_m to a split.
  void map_forward_detection(SensorChain& chain, const Detection& detection, int side, bool undecided_track = false);
  // forward2d: one detection on its own angle (no track fusion), after the side and DOA checks.
  void map_forward_own(const Detection& detection, int side);
  void map_two_sensor(std::size_t sensor, std::vector<Detection> detections, double stamp_s);
  // two_sensor3d pairs a PairFusion released: at the fit's point, or at their own intersections.
  void map_fused_pairs(const std::vector<FusedPair>& pairs);
  // Hits at points seen by d's radar (and, for two_sensor3d, also from also_seen_from).
  void add_points(const Detection& d, const std::vector<WeightedPoint>& points,
                  const std::optional<Vec3>& also_seen_from = std::nullopt);
  // World points (with evidence weights) of one planar detection (side2d / forward2d).
  std::vector<WeightedPoint> project_planar_mode(const Detection& detection);
  void map_ring(const Detection& detection);
  void count_reject(ProjectionReject reject);
  // geometry.pass_alignment: the fits PairFusion made since the last call, to the alignment.
  void observe_pair_fits();
  // A detection's radar pose in the map frame (the pass alignment's correction; as is without).
  Detection in_map_frame(const Detection& detection) const;
  Vec3 in_map_frame(const Vec3& p_odom) const { return alignment_ ? alignment_->to_map(p_odom) : p_odom; }
  Eigen::Quaterniond in_map_frame(const Eigen::Quaterniond& q_odom) const {
    return alignment_ ? alignment_->rotation_q() * q_odom : q_odom;
  }
  // Angle-sensitivity factor f_a for a detection mapped at p_world (1 without a table).
  double angle_factor(const Detection& detection, const Vec3& p_world) const;

  PipelineOptions options_;
  RadarMap& map_;
  std::vector<SensorChain> chains_;
  std::array<std::optional<PendingBatch>, 2> pending_;
  // two_sensor3d, geometry.track_fusion: the live pairs of tracks.
  PairFusion pair_fusion_{ProjectionOptions{}};
  // geometry.pass_alignment: the odometry's drift between passes (two_sensor3d).
  std::optional<PassAlignment> alignment_;
  PipelineStats stats_;
  PipelineObserver* observer_ = nullptr;
  std::vector<VoxelKey> miss_keys_;  // one line's free space (reused)
  std::vector<RadarMap::MissUpdate> misses_;
};

}  // namespace omni
