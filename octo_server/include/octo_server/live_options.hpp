#pragma once
// Options of the live server (configuration section `live`): the frame queue between the source
// and the mapping thread, autosaving, and how live sweeps are matched to poses.

#include "radar_io/pose_stream.hpp"

namespace omni {

struct LiveOptions {
  int queue_frames = 1024;      // whole frames buffered between source and mapping; the oldest go
  double autosave_s = 30.0;     // save the map every this many seconds while it changes; 0 = never
  PoseMatchOptions pose_match;  // live.pose_max_gap_s, live.pose_wait_s (tcp: and --poses)
};

}  // namespace omni
