#pragma once
// ~detections (README "ROS node"): the points the pipeline maps, one sensor_msgs/PointCloud2 per
// range line (x y z intensity in the map frame), for tuning. A PipelineObserver on the live mapper's
// pipeline: a line's batch is published when the next line starts, or by flush() (the map
// publisher's tick), so no batch waits for the next line. A message is stamped with the data time
// it was mapped at: the newest of its line's and its detections' stamps, never earlier than the
// message before (a track's fusion releases detections that waited for its fit, and their own
// stamps are older).

#include <atomic>
#include <mutex>
#include <optional>
#include <vector>

#include "octo_server/pipeline/pipeline.hpp"
#include "octo_server/ros/node.hpp"

namespace omni {

class DetectionTap : public PipelineObserver {
 public:
  // `node` is not owned and must outlive the tap.
  explicit DetectionTap(ros_io::RosNode& node) : node_(node) {}

  // Publishes the previous line's batch (the pipeline's thread, under the map's write lock).
  void on_line(const RangeLine& line) override;
  // Adds a mapped detection's point (p_world set) to the batch; rejected ones are not published.
  void on_detection(const Detection& detection, const std::optional<Vec3>& p_world) override;
  // Publishes the pending batch. Call under the map's read lock, so that no line is half mapped.
  void flush();

  // Points and messages published so far.
  long points() const { return points_.load(); }
  long messages() const { return messages_.load(); }

 private:
  void publish_locked();

  ros_io::RosNode& node_;
  std::mutex mutex_;  // guards the batch
  std::vector<ros_io::CloudPoint> batch_;
  double stamp_s_ = 0.0;       // of the pending batch
  double line_stamp_s_ = 0.0;  // the newest line's data time
  double published_s_ = 0.0;   // the last message's stamp
  std::atomic<long> points_{0}, messages_{0};
};

}  // namespace omni
