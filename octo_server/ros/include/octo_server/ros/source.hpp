#pragma once
// `--source ros`: the radar topic as a live Source. The node (octo_server/ros/node.hpp) hands each
// RadarEcho over as it arrives; next() decodes it into sweeps with the raw chain of bags
// (radar_io/signal/range_processor.hpp) and gives each sweep its pose at its own stamp from the tf
// buffer: map -> odom (held before its first and after its last sample; identity when no map frame
// is ever published, which the log says once) times odom -> base (odometry screened like a bag's:
// repeats and broken poses dropped, radar_io/pose/filter.hpp). A sweep waits up to ros.tf_timeout_s
// for these, in time order; for a correction after its stamp also only until odometry runs that
// far past it (a bag's sweep waits 1 s of bag time, radar_io/bag/source.hpp). Stamps more than 1 s
// before the newest handed out (a restarted rosbag play) start a new stream: the restart handler
// flushes the pipeline and mapping continues (the node clears its tf buffer likewise); sweeps stamped
// slightly before the newest are dropped and counted. Nothing mapped is touched.

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "octo_server/config/app_config.hpp"
#include "octo_server/ros/node.hpp"
#include "octo_server/ros/options.hpp"
#include "radar_io/core/live_source.hpp"
#include "radar_io/pose/filter.hpp"
#include "radar_io/signal/range_processor.hpp"

namespace omni {

using LogLine = std::function<void(const std::string&)>;

// What the ROS source received, used and dropped.
struct RosSourceCounts {
  long radar_messages = 0;       // accepted RadarEcho messages
  long radar_refused = 0;        // another type / MD5, or undecodable bytes
  long radar_inbox_dropped = 0;  // messages dropped because decoding fell behind (oldest first)
  long sweeps = 0;               // decoded from accepted messages
  long sweeps_mapped = 0;        // handed out with a pose
  long sweeps_before_first_pose = 0;
  long sweeps_tf_timeout = 0;       // no odometry at the stamp within ros.tf_timeout_s
  long sweeps_stamp_backwards = 0;  // stamped at or before a sweep already handed out (by < 1 s)
  long stream_restarts = 0;         // radar stamps jumped back by more than 1 s: a new stream
  long odometry_restarts = 0;       // odometry stamps jumped back by more than 1 s
  long map_odom_held = 0;           // sweeps given the latest map -> odom (none at their stamp in time)
  long odometry_accepted = 0, odometry_repeats = 0, odometry_invalid = 0, odometry_not_increasing = 0;
};

class RosSource : public LiveSource {
 public:
  // Starts the node (ros::init, waits for the master); nothing arrives before node().start().
  // `info` and `warn` receive the log lines (from ROS threads too).
  RosSource(const AppConfig& config, const RosOptions& ros, const std::vector<std::string>& ros_args, LogLine info,
            LogLine warn);
  ~RosSource() override;

  std::optional<Frame> next() override;
  double data_seconds() const override;
  std::string describe() const override;
  std::vector<std::pair<std::string, double>> counters() const override;
  std::vector<std::string> warnings() const override;
  void interrupt() override;
  LinkStatus link_status() const override;

  ros_io::RosNode& node() { return *node_; }
  // Called (on next()'s thread, before the new stream's first frame) when the radar's stamps jump
  // back; set before the mapper starts.
  void set_on_restart(std::function<void()> on_restart) { on_restart_ = std::move(on_restart); }
  RosSourceCounts counts() const;
  // Seconds since the last radar message arrived, and the frames handed out so far.
  double idle_s() const;
  // Arrival times of the frames handed out with stamps <= stamp_s, oldest first, forgotten once taken
  // (for the arrival -> publish latency).
  std::vector<std::chrono::steady_clock::time_point> take_arrivals(double stamp_s);

 private:
  struct Inbound {
    RadarEcho echo;
    std::chrono::steady_clock::time_point arrived;
  };
  struct Pending {
    SweepProfile sweep;
    std::chrono::steady_clock::time_point arrived, deadline;
  };
  enum class Resolve { Found, Wait, Drop };

  void on_echo(RadarEcho&& echo, std::chrono::steady_clock::time_point arrived);
  void on_odometry(const OdometryRecord& odometry);
  // Moves the echoes received into pending_ (blocking for one when `block` and none is pending).
  bool take_echoes(bool block);
  Resolve resolve(const Pending& p, Iso3& T_map_base);
  Frame emit(Pending& p, const Iso3& T_map_base);
  void warn_once(const std::string& key, const std::string& line);

  const AppConfig config_;
  const RosOptions ros_;
  LogLine info_, warn_;
  Iso3 T_base_radar_config_;
  std::optional<Iso3> T_mount_fix_;  // T_base_radar(tf) * T_base_radar(config)^-1, once decided
  RangeProcessor processor_;         // next()'s thread only
  std::vector<SweepProfile> decoded_;
  std::deque<Pending> pending_;  // sorted by stamp; next()'s thread only
  std::optional<double> last_stamp_s_;
  std::optional<std::chrono::steady_clock::time_point> first_arrival_;
  bool map_absent_told_ = false;
  std::function<void()> on_restart_;
  PoseFilter odom_filter_;             // the odometry subscription's thread only
  std::optional<double> last_odom_s_;  // ... as this: the newest accepted odometry stamp

  mutable std::mutex mutex_;  // guards the fields below
  std::condition_variable inbox_cv_;
  std::deque<Inbound> inbox_;
  std::size_t inbox_capacity_;
  bool stop_ = false;
  RosSourceCounts counts_;
  std::optional<double> first_stamp_s_, newest_stamp_s_;
  std::chrono::steady_clock::time_point last_echo_at_ = std::chrono::steady_clock::now();
  std::deque<std::pair<double, std::chrono::steady_clock::time_point>> arrivals_;
  std::set<std::string> warned_;
  std::vector<std::string> warnings_;
  std::string last_error_;

  std::unique_ptr<ros_io::RosNode> node_;  // last: its callbacks use the fields above
};

}  // namespace omni
