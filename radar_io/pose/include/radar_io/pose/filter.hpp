#pragma once
// Screens a recorded stream of stamped poses (odometry, or tf's map -> odom) before it is
// interpolated: repeats, broken values and time running backwards are dropped and counted.

#include "radar_io/core/stamped_transform.hpp"
#include "radar_io/core/types.hpp"

namespace omni {

enum class PoseVerdict {
  Accepted,
  Repeat,         // same pose as the last accepted one, stamp within the repeat window of it
  Invalid,        // NaN / inf in stamp or values, or a quaternion far from unit length
  NotIncreasing,  // stamp at or before the last accepted one (and not a repeat)
};

struct PoseFilterCounts {
  long accepted = 0;
  long repeats = 0;
  long invalid = 0;
  long not_increasing = 0;
};

class PoseFilter {
 public:
  // `repeat_window_s` >= 0: how close two stamps with identical values must be for the second
  // message to be a repeat (the Kobuki driver publishes such; they break interpolation). Equal
  // values further apart are kept: the robot stood still.
  explicit PoseFilter(double repeat_window_s);

  // Verdict on the next record; for Accepted, T_out is its pose (quaternion normalised) and it
  // becomes the reference for the next call.
  PoseVerdict check(const StampedTransform& record, Iso3& T_out);

  const PoseFilterCounts& counts() const { return counts_; }

 private:
  double repeat_window_s_;
  bool has_last_ = false;
  StampedTransform last_;
  PoseFilterCounts counts_;
};

}  // namespace omni
