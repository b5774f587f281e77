#pragma once
// The radar's mount on the robot (base_footprint -> radar), docs/frames-and-signs.md#mount.

#include <cmath>

#include "radar_io/core/types.hpp"

namespace omni {

struct RadarMount {
  double x = 0.0, y = 0.0, z = 0.0;                       // metres, in the base frame
  double roll_deg = 0.0, pitch_deg = 0.0, yaw_deg = 0.0;  // ZYX intrinsic: yaw, then pitch, roll
  bool inverted = false;                                  // rotated 180 deg about the boresight: negates the DOA angle

  // T_base_radar: maps points in the radar frame into the base frame. `inverted` adds the
  // 180 deg roll about the boresight (+x) on top of roll_deg.
  Iso3 T_base_radar() const {
    constexpr double kDeg = M_PI / 180.0;
    const double roll = roll_deg * kDeg + (inverted ? M_PI : 0.0);
    Iso3 T = Iso3::Identity();
    T.translation() = Vec3(x, y, z);
    T.linear() = (Eigen::AngleAxisd(yaw_deg * kDeg, Vec3::UnitZ()) *
                  Eigen::AngleAxisd(pitch_deg * kDeg, Vec3::UnitY()) * Eigen::AngleAxisd(roll, Vec3::UnitX()))
                     .toRotationMatrix();
    return T;
  }
};

}  // namespace omni
