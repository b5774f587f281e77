#pragma once
// A Source from a pose-less sweep feed (the USB kit) and a pose input (`--poses URI`): each sweep,
// stamped on arrival with the host clock, waits for the poses around its stamp and gets the
// interpolated one (radar_io/pose/stream.hpp). Sweeps no pose matches are dropped and counted. The feed
// is read on its own thread into a bounded queue, so waiting for a pose never stalls the
// acquisitions (the oldest queued sweeps are dropped and counted when the queue is full).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "radar_io/core/live_source.hpp"
#include "radar_io/core/sweep_feed.hpp"
#include "radar_io/link/pose_input.hpp"
#include "radar_io/pose/stream.hpp"

namespace omni {

// Opens the pose provider that fills the given stream.
using PoseProviderFactory = std::function<std::unique_ptr<PoseProvider>(PoseStream&)>;

class PosedSource : public LiveSource {
 public:
  // Starts the pose input on `poses_uri` (throws like PoseInput). Throws std::invalid_argument
  // for an empty feed.
  PosedSource(std::unique_ptr<SweepFeed> feed, const std::string& poses_uri, PoseMatchOptions match,
              std::size_t max_queued_sweeps = 4096);
  // The same with another pose provider (`--poses ros`), made with this source's stream.
  PosedSource(std::unique_ptr<SweepFeed> feed, const PoseProviderFactory& make_poses, PoseMatchOptions match,
              std::size_t max_queued_sweeps = 4096);
  ~PosedSource() override;

  // The next sweep with its pose T_world_base (the pose stream's frame is the world).
  std::optional<Frame> next() override;
  double data_seconds() const override;
  // "usb:RDK00042 + poses tcp:127.0.0.1:7000".
  std::string describe() const override;
  void interrupt() override;
  // The feed's counters plus the pose input's and the matching's: "sweeps_before_first_pose",
  // "sweeps_in_pose_gap", "sweeps_pose_timeout" (their sum is sweeps_without_pose).
  LinkStatus link_status() const override;
  // Records the feed's radar messages and, for every sweep mapped, the pose it was given (as
  // odometry; the pose input's frame is the world, so no map -> odom is written).
  bool attach_recorder(RecordSink* sink) override;

  // The pose input's UDP port (tests bind port 0).
  std::uint16_t pose_udp_port() const { return input_->udp_port(); }

 private:
  // The recorder is fed from two threads (echoes on acquisition, poses on matching).
  class LockedSink : public RecordSink {
   public:
    RecordSink* target = nullptr;
    std::mutex mutex;
    void on_echo(const RadarEcho& echo) override;
    void on_odometry(double stamp_s, const Iso3& T_odom_base) override;
    void on_map_odom(double stamp_s, const Iso3& T_map_odom) override;
  };
  void acquire();  // the feed's thread

  std::unique_ptr<SweepFeed> feed_;
  LockedSink record_;
  std::size_t max_queued_;
  std::thread reader_;
  std::condition_variable queued_cv_;
  struct Acquired {
    StampedSweep sweep;
    std::chrono::steady_clock::time_point at;  // when the feed delivered it
  };
  std::deque<Acquired> queue_;  // guarded by mutex_
  bool feed_ended_ = false;     // guarded by mutex_
  long queue_dropped_ = 0;      // guarded by mutex_
  PoseStream poses_;
  std::unique_ptr<PoseProvider> input_;
  std::atomic<bool> stop_{false};
  mutable std::mutex mutex_;  // guards the counters below
  long before_first_ = 0, in_gap_ = 0, timed_out_ = 0;
  double first_stamp_s_ = 0.0, last_stamp_s_ = 0.0;
  bool any_ = false;
};

}  // namespace omni
