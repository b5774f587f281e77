#pragma once
// Options of the live server (configuration section `live`): the frame queue between the source
// and the mapping thread, autosaving, and how live sweeps are matched to poses.

#include "radar_io/pose/stream.hpp"

namespace omni {

struct LiveOptions {
  int queue_frames = 1024;  // whole frames buffered between source and mapping; the oldest go
  // The idle mapping thread wakes for this many queued frames or when the oldest has waited
  // wake_hold_ms (octo_server/live/queue.hpp): at 20k sweeps/s one wake serves 8 frames (radar_bench
  // live_max_sweeps_per_s 15-16k with a wake per frame, 23-24k with these), for at most
  // 2 ms more latency (p50 0.04 -> 0.6 ms at 2000 sweeps/s).
  int wake_batch_frames = 8;
  double wake_hold_ms = 1.0;
  double autosave_s = 30.0;     // save the map every this many seconds while it changes; 0 = never
  PoseMatchOptions pose_match;  // live.pose_max_gap_s, live.pose_wait_s (tcp: and --poses)
  double link_timeout_s = 5.0;  // tcp: a link silent this long is taken as lost and reconnected; 0 = never
};

}  // namespace omni
