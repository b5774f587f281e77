#pragma once
// The text line format of the pose input (README.md, "Pose input"), one odometry pose a line:
//   STAMP FRAME X Y Z QX QY QZ QW [VX VY VZ WX WY WZ]
// STAMP in seconds on the host's clock (UNIX time, as the sweeps are stamped), FRAME the parent
// frame of base_footprint (e.g. odom), position in metres, orientation as a unit quaternion, the
// optional twist in the base frame (m/s, rad/s). Fields are separated by spaces or tabs; blank
// lines and lines starting with '#' carry nothing.

#include <optional>
#include <string>
#include <string_view>

#include "radar_io/core/pose_sample.hpp"

namespace omni {

struct PoseLineResult {
  std::optional<PoseSample> pose;  // empty for a blank/comment line or a rejected one
  std::string error;               // why the line was rejected ("" otherwise), naming the field
};

// Parses one line (without its newline; a trailing '\r' is ignored). Rejected: a field count
// other than 9 or 15, a number that does not parse or is not finite, a quaternion whose squared
// norm is off 1 by more than 0.01 (it is normalised otherwise).
PoseLineResult parse_pose_line(std::string_view line);

// The line of a pose (no newline), with enough digits to read back the same doubles.
std::string format_pose_line(const PoseSample& pose);

}  // namespace omni
