#pragma once
// `--ros-publish-raw` (README "ROS node"): the kit as a ROS driver. Every radar message a source
// receives (the USB kit's, before decoding) is published as omniradar/RadarEcho (the contract's
// definition and MD5) on the radar topic by the node octo_server, so that `rosbag record` writes
// thesis-format bags from the kit. A RecordSink: the source hands it its messages as a recorder.

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "radar_io/core/record_sink.hpp"

namespace omni::ros_io {

class RawEchoPublisher : public RecordSink {
 public:
  // ros::init (node octo_server, master from ROS_MASTER_URI; waits for it) and advertises `topic`.
  RawEchoPublisher(const std::vector<std::string>& ros_args, const std::string& topic);
  // Unadvertises and shuts the node down.
  ~RawEchoPublisher() override;
  RawEchoPublisher(const RawEchoPublisher&) = delete;
  RawEchoPublisher& operator=(const RawEchoPublisher&) = delete;

  // Publishes one message (header seq counts from 0; a stamp ROS time cannot hold is counted, not sent).
  void on_echo(const RadarEcho& echo) override;
  // The kit's poses are the robot's business: not published.
  void on_odometry(double, const Iso3&) override {}
  void on_map_odom(double, const Iso3&) override {}

  long published() const { return published_.load(); }
  long refused() const { return refused_.load(); }
  // The node's name and the topic, as resolved (e.g. "/octo_server", "/omniradar_node/radar_raw").
  std::string describe() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::atomic<long> published_{0}, refused_{0};
};

}  // namespace omni::ros_io
