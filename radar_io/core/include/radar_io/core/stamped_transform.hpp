#pragma once
// A stamped rigid transform as ROS messages carry one (odometry, tf), as a plain value.

#include <string>

#include "radar_io/core/types.hpp"

namespace omni {

// A stamped transform as a ROS message carries it: the pose of child_frame_id in frame_id
// (position, then orientation as a quaternion), values exactly as stored, unchecked.
struct StampedTransform {
  double stamp_s = 0.0;
  std::string frame_id;        // no leading '/'
  std::string child_frame_id;  // no leading '/'
  Vec3 position = Vec3::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

// One nav_msgs/Odometry (its pose; frame_id = odom, child = base_footprint) or one transform of a
// tf2_msgs/TFMessage.
using OdometryRecord = StampedTransform;
using TransformRecord = StampedTransform;

// T_frame_child of a record whose values are finite and whose quaternion's squared norm lies
// within 0.01 of 1 (tf2's tolerance; it is normalised); false otherwise.
bool to_isometry(const StampedTransform& record, Iso3& T_frame_child);

}  // namespace omni
