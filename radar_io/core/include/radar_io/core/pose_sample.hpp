#pragma once
// One odometry pose of base_footprint as a live link or a pose input delivers it: the stamp, the
// parent frame's name, position and orientation (the pose T_frame_base) and an optional twist.

#include <optional>
#include <string>

#include "radar_io/core/types.hpp"

namespace omni {

// Velocity of the base in its own frame (child frame, as nav_msgs/Odometry's twist).
struct BaseTwist {
  Vec3 v_base_mps = Vec3::Zero();  // linear
  Vec3 w_base_rps = Vec3::Zero();  // angular
};

struct PoseSample {
  double stamp_s = 0.0;
  std::string frame_id = "odom";  // parent frame of the pose ("odom", "map", ...)
  Vec3 p_frame_base = Vec3::Zero();
  Eigen::Quaterniond q_frame_base = Eigen::Quaterniond::Identity();  // unit quaternion
  std::optional<BaseTwist> twist;

  // The pose as an isometry: maps base points into the parent frame.
  Iso3 T_frame_base() const {
    Iso3 T = Iso3::Identity();
    T.linear() = q_frame_base.toRotationMatrix();
    T.translation() = p_frame_base;
    return T;
  }
};

// The sample of a pose T_frame_base (rotation as a normalised quaternion).
inline PoseSample pose_sample_of(double stamp_s, const std::string& frame_id, const Iso3& T_frame_base) {
  PoseSample s;
  s.stamp_s = stamp_s;
  s.frame_id = frame_id;
  s.p_frame_base = T_frame_base.translation();
  s.q_frame_base = Eigen::Quaterniond(T_frame_base.linear()).normalized();
  return s;
}

}  // namespace omni
