#pragma once
// `--poses ros` (README "ROS node"): the kit's poses from tf instead of the pose-line input. The node
// octo_server, without the radar topic and the map topics, reads odometry (`bag.odom_topic`,
// screened as --source ros screens it), /tf and /tf_static into its tf2 buffer; every new stamp of
// `bag.odom_frame -> ros.base_frame` gives one pose map -> base at that stamp (map -> odom at it,
// else the latest, else identity while there is none) into the PoseStream the kit's sweeps are
// matched with (radar_io/link/posed_source.hpp). The kit stamps sweeps with the host clock: tf must
// be stamped with it too (ros::Time::now() of a robot on the same machine or a synchronised one).

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "octo_server/config/app_config.hpp"
#include "octo_server/ros/node.hpp"
#include "octo_server/ros/source.hpp"
#include "radar_io/link/pose_input.hpp"
#include "radar_io/pose/filter.hpp"

namespace omni {

class TfPoses : public PoseProvider {
 public:
  // Starts the node (waits for the master) and the thread that turns tf into poses in `stream`
  // (not owned; must outlive this object).
  TfPoses(const AppConfig& config, const std::vector<std::string>& ros_args, PoseStream& stream, LogLine info,
          LogLine warn);
  // Stops the thread and the node, then closes the stream.
  ~TfPoses() override;

  // "connected" while the node runs; counters "poses_from_tf", "odometry_accepted", "odometry_rejected",
  // "tf_messages" and the stream's.
  LinkStatus link_status() const override;
  const std::string& uri() const override { return uri_; }

 private:
  void run();
  void on_odometry(const OdometryRecord& odometry);

  const AppConfig config_;
  const std::string uri_ = "ros";
  PoseStream& stream_;
  LogLine info_, warn_;
  PoseFilter odom_filter_;  // the odometry subscription's thread only
  std::atomic<long> accepted_{0}, rejected_{0}, poses_{0};
  std::atomic<bool> stop_{false};
  std::unique_ptr<ros_io::RosNode> node_;
  std::thread thread_;
};

}  // namespace omni
