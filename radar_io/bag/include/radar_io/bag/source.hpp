#pragma once
// A thesis recording as a Source ("bag:FILE.bag", docs/data-formats.md#bag-layout): streams the
// bag message by message, decodes every RadarEcho into sweeps (radar_io/signal/range_processor.hpp), drops
// repeated or broken odometry (radar_io/pose/filter.hpp) and stamps each sweep with the robot pose
// map -> odom -> base interpolated at the sweep's own stamp (radar_io/bag/poses.hpp).
//
// A sweep waits until odometry (and, when the bag has any, a map -> odom correction) stamped at
// or after it has been read, at most kPoseWait_s of bag time; then a correction is held from the
// last one, and a sweep still beyond the last odometry is skipped as "after the last pose".
// Sweeps before the first odometry are skipped too. Memory stays bounded: only sweeps within
// that wait, and the poses they need, are kept.

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "radar_io/bag/options.hpp"
#include "radar_io/bag/poses.hpp"
#include "radar_io/bag/reader.hpp"
#include "radar_io/core/mileage.hpp"
#include "radar_io/core/mount.hpp"
#include "radar_io/core/source.hpp"
#include "radar_io/pose/filter.hpp"
#include "radar_io/signal/range_processor.hpp"

namespace omni {

inline constexpr double kPoseWait_s = 1.0;

// What a BagSource read, used and skipped.
struct BagStats {
  long radar_messages = 0;
  long sweeps = 0;         // decoded from accepted messages
  long sweeps_mapped = 0;  // handed out with a pose
  long sweeps_before_first_pose = 0;
  long sweeps_after_last_pose = 0;
  long sweeps_out_of_order = 0;  // stamped at or before a sweep already handed out
  long odometry_messages = 0;
  long tf_messages = 0;
  long tf_without_map_odom = 0;  // /tf messages holding no map -> odom transform
  long map_messages = 0;
  long maps_invalid = 0;          // /map messages whose size or origin does not add up
  long odometry_other_frame = 0;  // odometry whose frame_id is not bag.odom_frame (used anyway)
  double radar_mileage_m = 0.0;   // path length of the radar over the sweeps handed out
};

class BagSource : public Source {
 public:
  // Opens the bag. Throws BagError when it is not a readable bag, or when it lacks the radar
  // topic (with the RadarEcho type and MD5) or the odometry topic: the message names the topic,
  // its configuration key and lists the bag's topics with their types.
  BagSource(const std::string& path, const BagOptions& options, const RadarParams& params, const RangeFftOptions& fft,
            const RadarMount& mount);

  std::optional<Frame> next() override;
  double progress() const override { return reader_.progress(); }
  double data_seconds() const override;
  std::string describe() const override { return "bag:" + reader_.path(); }
  // The latest valid lidar map (/map) read so far.
  const OccupancyGrid* reference_map() const override { return lidar_ ? &*lidar_ : nullptr; }
  std::vector<std::pair<std::string, double>> counters() const override;
  std::vector<std::string> warnings() const override;
  // Records every radar message read and the odometry and corrections accepted.
  bool attach_recorder(RecordSink* sink) override;

  const BagStats& stats() const { return stats_; }
  const BagReadStatus& read_status() const { return reader_.status(); }
  const PoseFilterCounts& odometry_counts() const { return odom_filter_.counts(); }
  const PoseFilterCounts& map_odom_counts() const { return tf_filter_.counts(); }
  const EchoCounts& echo_counts() const { return processor_.decoder().counts(); }

 private:
  struct PendingSweep {
    double record_time_s;
    SweepProfile sweep;
  };
  void handle(const BagMessage& message);
  void handle_echo(const RadarEcho& echo, double record_time_s);
  void handle_odometry(const OdometryRecord& odometry);
  void handle_tf(const std::vector<TransformRecord>& transforms);
  void handle_map(const OccupancyGrid& grid);
  // Hands out the pending sweeps whose poses are known or no longer awaited at bag time now_s.
  void release(double now_s);
  void emit(PendingSweep& pending, const Iso3& T_map_base);

  BagOptions options_;
  BagReader reader_;
  RangeProcessor processor_;
  Iso3 T_base_radar_;
  BagPoses poses_;
  PoseFilter odom_filter_, tf_filter_;
  bool bag_has_tf_ = false;
  BagMessage message_;
  std::vector<SweepProfile> decoded_;
  std::deque<PendingSweep> pending_;  // sorted by sweep stamp
  std::deque<Frame> ready_;
  std::optional<double> first_stamp_s_, last_stamp_s_;
  RadarMileage mileage_;
  std::optional<OccupancyGrid> lidar_;
  std::string odom_frame_seen_, last_echo_rejection_;
  RecordSink* sink_ = nullptr;
  bool finished_ = false;
  BagStats stats_;
};

}  // namespace omni
