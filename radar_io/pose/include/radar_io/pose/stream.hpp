#pragma once
// A live stream of odometry poses, and the matching of sweeps to them: a sweep stamped t gets the
// pose interpolated between the poses just before and just after t, as for bags (the same
// PoseFilter screens repeats and the same PoseTrack interpolates). Thread-safe: one thread adds
// poses while another waits for the pose of a sweep.

#include <atomic>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <string>

#include "radar_io/core/pose_sample.hpp"
#include "radar_io/pose/filter.hpp"
#include "radar_io/pose/track.hpp"

namespace omni {

// How sweeps are matched to poses (configuration section `live`).
struct PoseMatchOptions {
  double max_gap_s = 0.5;             // poses further apart than this are not interpolated between
  double wait_s = 0.5;                // how long a sweep waits for a pose at or after its stamp
  double keep_s = 10.0;               // poses kept behind the newest one
  double duplicate_window_s = 0.005;  // a pose equal to the previous one and this close: a repeat
};

enum class PoseMatch {
  Found,        // T_frame_base holds the pose
  NotYet,       // no pose at or after t yet (wait, or give up after wait_s)
  BeforeFirst,  // t lies before the oldest pose kept: it will never get one
  Gap,          // the poses around t are more than max_gap_s apart
};

struct PoseStreamStats {
  long accepted = 0;
  long duplicates = 0;    // repeats dropped before interpolation
  long out_of_order = 0;  // not newer than the previous pose (or not finite): dropped
  long wrong_frame = 0;   // another frame than the stream's first pose: dropped
  std::string frame_id;   // the stream's frame ("" before the first pose)
  double newest_stamp_s = 0.0;
};

class PoseStream {
 public:
  explicit PoseStream(PoseMatchOptions options = {});

  // Adds the next pose. Dropped (and counted) when it repeats the previous one, is not newer
  // than it, or names another frame than the first accepted pose. Returns whether it was kept.
  bool add(const PoseSample& pose);

  // The pose at t_s from the poses received so far (never blocks).
  PoseMatch lookup(double t_s, Iso3& T_frame_base) const;

  // Like lookup, but while the answer is NotYet waits up to options.wait_s of wall time for a
  // newer pose (returning early on close() or when *stop becomes true).
  PoseMatch wait_for(double t_s, Iso3& T_frame_base, const std::atomic<bool>* stop = nullptr);

  // No more poses will come: wakes waiters (their answers stay NotYet).
  void close();

  PoseStreamStats stats() const;
  const PoseMatchOptions& options() const { return options_; }

 private:
  PoseMatch lookup_locked(double t_s, Iso3& T_frame_base) const;

  PoseMatchOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable added_;
  PoseFilter filter_;
  PoseTrack track_;
  std::deque<double> stamps_s_;  // the track's stamps, for the gap check
  bool closed_ = false;
  PoseStreamStats stats_;
};

}  // namespace omni
