#pragma once
// Records a run as a ROS 1 bag in the thesis layout (docs/data-formats.md#bag-layout), with Debian's
// rosbag_storage, so that the original tools (rosbag, rqt_bag, the thesis's Matlab) read it and
// BagReader maps it to the same result.

#include <cstdint>
#include <memory>
#include <string>

#include "radar_io/bag/options.hpp"
#include "radar_io/bag/records.hpp"
#include "radar_io/core/record_sink.hpp"

namespace omni {

// Frame of the robot's base in the odometry messages written (REP 105).
inline constexpr const char* kBaseFrame = "base_footprint";

class BagWriter : public RecordSink {
 public:
  // Creates "<path>.active" (uncompressed, as `rosbag record` writes) and renames it onto `path`
  // in close(); a killed recording leaves the .active file, which BagReader still maps. Topics
  // and frames come from `options`. Throws BagError when the file cannot be created.
  BagWriter(const std::string& path, const BagOptions& options);
  // Closes if close() was not called; errors are then lost (call close() to see them).
  ~BagWriter() override;
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  // omniradar/RadarEcho on options.radar_topic, bag time = its stamp (at least 1 ns: ROS 1
  // rejects time 0). Throws BagError (naming the file) for a stamp ROS 1 time cannot hold.
  void on_echo(const RadarEcho& echo) override;
  // nav_msgs/Odometry (odom_frame -> base_footprint) on options.odom_topic.
  void on_odometry(double stamp_s, const Iso3& T_odom_base) override;
  // tf2_msgs/TFMessage holding map_frame -> odom_frame on options.tf_topic.
  void on_map_odom(double stamp_s, const Iso3& T_map_odom) override;
  // nav_msgs/OccupancyGrid on options.map_topic, as received (a re-recorded bag keeps its /map).
  void on_map(const OccupancyGrid& grid) override;

  // Writes the index and renames the file into place. Idempotent. Throws BagError.
  void close();

  const std::string& path() const { return path_; }
  long messages() const { return messages_; }

 private:
  class Impl;
  std::string path_;
  BagOptions options_;
  std::unique_ptr<Impl> impl_;
  long messages_ = 0;
};

}  // namespace omni
