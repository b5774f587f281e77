#pragma once
// Options of the ROS 1 node (configuration section `ros`, `octo_server --source ros`). Topics and the
// map and odometry frames are the `bag.*` keys, shared with bags.

#include <string>

namespace omni {

struct RosOptions {
  // The map topics are published at most this often, and only when the map changed.
  double publish_rate_hz = 2.0;
  // How long (wall time) a sweep waits for the transforms at its stamp: odom -> base_frame, and
  // map -> odom once the map frame is known (that one also only until odometry is this far past
  // the sweep, in data time). A sweep without odometry then is dropped (counted as
  // sweeps_tf_timeout); without map -> odom it takes the latest correction (map_odom_held).
  double tf_timeout_s = 0.5;
  // When no radar message arrived for this long (a played bag ended, the robot's driver paused),
  // the pipeline is flushed as at the end of a stream, so the published map holds every sweep
  // received (the offline map of the same data); 0: never.
  double flush_idle_s = 2.0;
  std::string base_frame = "base_footprint";  // child of the odometry (REP 105)
  // The radar's frame in tf: when base_frame -> radar_frame is published, the radar's pose is taken
  // from tf instead of radar.mount; "" uses radar.mount always.
  std::string radar_frame = "radar";
};

}  // namespace omni
