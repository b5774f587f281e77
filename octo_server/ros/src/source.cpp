#include "octo_server/ros/source.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace omni {

namespace {

using Clock = std::chrono::steady_clock;

// A stamp this much before the newest one means time jumped back: a new stream (s).
constexpr double kJumpBack_s = 1.0;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::string describe_pose(const Iso3& T) {
  const Vec3 p = T.translation();
  const Vec3 ypr = T.linear().eulerAngles(2, 1, 0) * (180.0 / M_PI);
  char buf[160];
  std::snprintf(buf, sizeof buf, "x %.3f y %.3f z %.3f m, yaw %.1f pitch %.1f roll %.1f deg", p.x(), p.y(), p.z(),
                ypr[0], ypr[1], ypr[2]);
  return buf;
}

}  // namespace

RosSource::RosSource(const AppConfig& config, const RosOptions& ros, const std::vector<std::string>& ros_args,
                     LogLine info, LogLine warn)
    : config_(config),
      ros_(ros),
      info_(std::move(info)),
      warn_(std::move(warn)),
      T_base_radar_config_(config.mount.T_base_radar()),
      processor_(config.radar, config.range_fft),
      odom_filter_(config.bag.odom_duplicate_window_s),
      inbox_capacity_(static_cast<std::size_t>(std::max(1, config.live.queue_frames))) {
  ros_io::NodeOptions o;
  o.ros_args = ros_args;
  o.radar_topic = config.bag.radar_topic;
  o.odom_topic = config.bag.odom_topic;
  o.map_frame = config.bag.map_frame;
  o.odom_frame = config.bag.odom_frame;
  o.base_frame = ros.base_frame;
  ros_io::NodeHandlers h;
  h.on_echo = [this](RadarEcho&& echo, Clock::time_point arrived) { on_echo(std::move(echo), arrived); };
  h.on_refused = [this](const std::string& reason) {
    {
      std::lock_guard lock(mutex_);
      ++counts_.radar_refused;
      last_error_ = reason;
    }
    warn_once("refused:" + reason, reason);
  };
  h.on_odometry = [this](const OdometryRecord& odometry) { on_odometry(odometry); };
  h.info = [this](const std::string& line) {
    if (info_) info_(line);
  };
  h.warn = [this](const std::string& line) {
    {
      std::lock_guard lock(mutex_);
      last_error_ = line;
    }
    if (warn_) warn_(line);
  };
  node_ = std::make_unique<ros_io::RosNode>(o, std::move(h));
  if (info_)
    info_("ros: node " + node_->name() + " subscribed to " + o.radar_topic + " (omniradar/RadarEcho), " + o.odom_topic +
          ", /tf, /tf_static; poses " + o.map_frame + " -> " + o.odom_frame + " -> " + o.base_frame);
}

RosSource::~RosSource() {
  interrupt();
}

void RosSource::on_echo(RadarEcho&& echo, Clock::time_point arrived) {
  {
    std::lock_guard lock(mutex_);
    ++counts_.radar_messages;
    last_echo_at_ = arrived;
    if (inbox_.size() >= inbox_capacity_) {
      inbox_.pop_front();
      ++counts_.radar_inbox_dropped;
    }
    inbox_.push_back(Inbound{std::move(echo), arrived});
  }
  inbox_cv_.notify_one();
}

void RosSource::on_odometry(const OdometryRecord& odometry) {
  Iso3 T;
  PoseVerdict v = odom_filter_.check(odometry, T);
  bool restarted = false;
  if (v == PoseVerdict::NotIncreasing && last_odom_s_ && odometry.stamp_s < *last_odom_s_ - kJumpBack_s) {
    // Time jumped back (a restarted rosbag play): a new odometry stream, screened afresh.
    odom_filter_ = PoseFilter(config_.bag.odom_duplicate_window_s);
    v = odom_filter_.check(odometry, T);
    restarted = true;
  }
  {
    std::lock_guard lock(mutex_);
    switch (v) {
      case PoseVerdict::Accepted:
        ++counts_.odometry_accepted;
        break;
      case PoseVerdict::Repeat:
        ++counts_.odometry_repeats;
        break;
      case PoseVerdict::Invalid:
        ++counts_.odometry_invalid;
        break;
      case PoseVerdict::NotIncreasing:
        ++counts_.odometry_not_increasing;
        break;
    }
    counts_.odometry_restarts += restarted;
  }
  if (restarted)
    warn_once("odom_restart", "ros: odometry on " + config_.bag.odom_topic + " jumped back in time from " +
                                  std::to_string(*last_odom_s_) + " s to " + std::to_string(odometry.stamp_s) +
                                  " s (a restarted rosbag play?): a new odometry stream (odometry_restarts)");
  if (v == PoseVerdict::NotIncreasing)
    warn_once("odom_backwards", "ros: odometry on " + config_.bag.odom_topic +
                                    " ran backwards in time; such poses are dropped (odometry_not_increasing)");
  if (v != PoseVerdict::Accepted) return;
  last_odom_s_ = odometry.stamp_s;
  OdometryRecord screened = odometry;
  screened.position = T.translation();
  screened.orientation = Eigen::Quaterniond(T.linear());
  node_->add_odometry(screened);
}

bool RosSource::take_echoes(bool block) {
  std::deque<Inbound> got;
  {
    std::unique_lock lock(mutex_);
    if (block) inbox_cv_.wait(lock, [&] { return stop_ || !inbox_.empty(); });
    if (stop_) return false;
    got.swap(inbox_);
  }
  for (Inbound& in : got) {
    decoded_.clear();
    if (processor_.process(in.echo, decoded_) == 0) {
      const std::string why = processor_.decoder().last_rejection();
      std::lock_guard lock(mutex_);
      last_error_ = "radar message rejected: " + why;
    }
    if (!first_arrival_) first_arrival_ = in.arrived;
    for (SweepProfile& s : decoded_) {
      Pending p{std::move(s), in.arrived, in.arrived + seconds(ros_.tf_timeout_s)};
      const auto at = std::upper_bound(pending_.begin(), pending_.end(), p.sweep.stamp_s,
                                       [](double t, const Pending& q) { return t < q.sweep.stamp_s; });
      pending_.insert(at, std::move(p));
    }
    std::lock_guard lock(mutex_);
    counts_.sweeps += static_cast<long>(decoded_.size());
  }
  return true;
}

std::optional<Frame> RosSource::next() {
  while (true) {
    if (!take_echoes(pending_.empty())) return std::nullopt;
    if (pending_.empty()) continue;
    const std::uint64_t seen = node_->tf_generation();
    Iso3 T_map_base;
    switch (resolve(pending_.front(), T_map_base)) {
      case Resolve::Found: {
        Frame f = emit(pending_.front(), T_map_base);
        pending_.pop_front();
        return f;
      }
      case Resolve::Drop:
        pending_.pop_front();
        break;
      case Resolve::Wait: {
        // New transforms, the sweep's deadline, or a periodic look at newly arrived echoes.
        const Clock::time_point until =
            std::min(pending_.front().deadline, Clock::now() + std::chrono::milliseconds(50));
        node_->wait_tf(seen, until);
        break;
      }
    }
  }
}

RosSource::Resolve RosSource::resolve(const Pending& p, Iso3& T_map_base) {
  const double t = p.sweep.stamp_s;
  const Clock::time_point now = Clock::now();
  const bool waited_out = now >= p.deadline;
  auto count = [&](long RosSourceCounts::*field) {
    std::lock_guard lock(mutex_);
    ++(counts_.*field);
  };
  if (last_stamp_s_ && t < *last_stamp_s_ - kJumpBack_s) {
    // A restarted rosbag play (or a radar clock reset): a new stream. The pipeline is flushed (no
    // range line spans the jump) and mapping continues; what is mapped stays.
    count(&RosSourceCounts::stream_restarts);
    warn_once("restart", "ros: radar stamps jumped back in time from " + std::to_string(*last_stamp_s_) + " s to " +
                             std::to_string(t) +
                             " s (a restarted rosbag play?): a new stream, the pipeline is flushed and mapping "
                             "continues (stream_restarts)");
    last_stamp_s_.reset();
    if (on_restart_) on_restart_();
  }
  if (last_stamp_s_ && t <= *last_stamp_s_) {
    count(&RosSourceCounts::sweeps_stamp_backwards);
    warn_once("backwards", "ros: radar stamps ran backwards (" + std::to_string(t) + " s after " +
                               std::to_string(*last_stamp_s_) +
                               " s): such sweeps are dropped (sweeps_stamp_backwards)");
    return Resolve::Drop;
  }
  const std::string& odom = config_.bag.odom_frame;
  const ros_io::TfLookup base = node_->lookup(odom, ros_.base_frame, t);
  if (base.status == ros_io::TfStatus::Past) {
    count(&RosSourceCounts::sweeps_before_first_pose);
    return Resolve::Drop;
  }
  if (base.status != ros_io::TfStatus::Ok) {
    if (!waited_out) return Resolve::Wait;
    count(&RosSourceCounts::sweeps_tf_timeout);
    warn_once("tf_timeout", "ros: no " + odom + " -> " + ros_.base_frame +
                                " at a sweep's stamp within ros.tf_timeout_s (" + std::to_string(ros_.tf_timeout_s) +
                                " s): such sweeps are dropped (sweeps_tf_timeout)");
    return Resolve::Drop;
  }
  Iso3 T_map_odom = Iso3::Identity();
  const std::string& map = config_.bag.map_frame;
  const std::optional<Iso3> first = node_->first_map_odom();
  if (!first) {
    // Before any map -> odom: wait one tf timeout after the first sweep, then map = odom.
    if (first_arrival_ && now < *first_arrival_ + seconds(ros_.tf_timeout_s)) return Resolve::Wait;
    if (!map_absent_told_ && info_)
      info_("ros: no " + map + " -> " + odom + " on /tf yet: the odometry frame is the map frame until one comes");
    map_absent_told_ = true;
  } else {
    const ros_io::TfLookup c = node_->lookup(map, odom, t);
    if (c.status == ros_io::TfStatus::Ok) {
      T_map_odom = c.T;
    } else if (c.status == ros_io::TfStatus::Past) {
      T_map_odom = *first;
    } else {
      // As for bags, but with ros.tf_timeout_s for the bag's kPoseWait_s: a correction is awaited
      // until odometry runs that far past the sweep (or the wall-time deadline), then the latest
      // is held.
      const std::optional<double> newest = node_->newest_stamp(odom, ros_.base_frame);
      if (!waited_out && !(newest && *newest > t + ros_.tf_timeout_s)) return Resolve::Wait;
      const ros_io::TfLookup latest = node_->lookup_latest(map, odom);
      T_map_odom = latest.status == ros_io::TfStatus::Ok ? latest.T : *first;
      count(&RosSourceCounts::map_odom_held);
    }
  }
  T_map_base = T_map_odom * base.T;
  return Resolve::Found;
}

Frame RosSource::emit(Pending& p, const Iso3& T_map_base) {
  if (!T_mount_fix_) {
    // The radar's mount, decided with the first frame: tf's base -> radar when published.
    const ros_io::TfLookup m = ros_.radar_frame.empty() || !node_->frame_known(ros_.radar_frame)
                                   ? ros_io::TfLookup{}
                                   : node_->lookup_latest(ros_.base_frame, ros_.radar_frame);
    if (m.status == ros_io::TfStatus::Ok) {
      T_mount_fix_ = m.T * T_base_radar_config_.inverse();
      // tf's mount equal to radar.mount but for rounding: exactly radar.mount, so that points on voxel
      // boundaries fall as in an offline run of the same data.
      const bool same =
          T_mount_fix_->translation().norm() < 1e-9 && Eigen::AngleAxisd(T_mount_fix_->linear()).angle() < 1e-9;
      if (same) T_mount_fix_ = Iso3::Identity();
      if (info_)
        info_("ros: radar mount from tf " + ros_.base_frame + " -> " + ros_.radar_frame + ": " + describe_pose(m.T) +
              (same ? " (radar.mount's)" : ""));
    } else {
      T_mount_fix_ = Iso3::Identity();
      if (info_)
        info_(
            "ros: radar mount from the configuration (radar.mount: " + describe_pose(T_base_radar_config_) + ")" +
            (ros_.radar_frame.empty() ? std::string() : "; tf has no " + ros_.base_frame + " -> " + ros_.radar_frame));
    }
  }
  Frame f;
  f.stamp_s = p.sweep.stamp_s;
  // The pipeline applies radar.mount; a virtual base makes that give tf's radar pose.
  f.T_world_base = T_map_base * *T_mount_fix_;
  f.profile = std::move(p.sweep.profile);
  f.received_at = p.arrived;
  last_stamp_s_ = f.stamp_s;
  std::lock_guard lock(mutex_);
  ++counts_.sweeps_mapped;
  if (!first_stamp_s_) first_stamp_s_ = f.stamp_s;
  newest_stamp_s_ = f.stamp_s;
  arrivals_.emplace_back(f.stamp_s, p.arrived);
  if (arrivals_.size() > 100000) arrivals_.pop_front();
  return f;
}

std::vector<Clock::time_point> RosSource::take_arrivals(double stamp_s) {
  std::vector<Clock::time_point> out;
  std::lock_guard lock(mutex_);
  while (!arrivals_.empty() && arrivals_.front().first <= stamp_s) {
    out.push_back(arrivals_.front().second);
    arrivals_.pop_front();
  }
  return out;
}

void RosSource::warn_once(const std::string& key, const std::string& line) {
  {
    std::lock_guard lock(mutex_);
    if (!warned_.insert(key.substr(0, 200)).second) return;
    warnings_.push_back(line);
  }
  if (warn_) warn_(line);
}

double RosSource::data_seconds() const {
  std::lock_guard lock(mutex_);
  return first_stamp_s_ ? *newest_stamp_s_ - *first_stamp_s_ : 0.0;
}

std::string RosSource::describe() const {
  return "ros:" + config_.bag.radar_topic;
}

double RosSource::idle_s() const {
  std::lock_guard lock(mutex_);
  return std::chrono::duration<double>(Clock::now() - last_echo_at_).count();
}

RosSourceCounts RosSource::counts() const {
  std::lock_guard lock(mutex_);
  return counts_;
}

std::vector<std::pair<std::string, double>> RosSource::counters() const {
  const RosSourceCounts c = counts();
  const ros_io::TfCounters tf = node_->tf_counters();
  return {{"radar_messages", c.radar_messages},
          {"radar_refused", c.radar_refused},
          {"radar_inbox_dropped", c.radar_inbox_dropped},
          {"sweeps", c.sweeps},
          {"sweeps_mapped", c.sweeps_mapped},
          {"sweeps_before_first_pose", c.sweeps_before_first_pose},
          {"sweeps_tf_timeout", c.sweeps_tf_timeout},
          {"sweeps_stamp_backwards", c.sweeps_stamp_backwards},
          {"map_odom_held", c.map_odom_held},
          {"odometry_messages", tf.odometry_messages},
          {"odometry_accepted", c.odometry_accepted},
          {"odometry_repeats", c.odometry_repeats},
          {"odometry_invalid", c.odometry_invalid},
          {"odometry_not_increasing", c.odometry_not_increasing},
          {"odometry_from_tf", tf.odometry_from_tf},
          {"tf_messages", tf.tf_messages},
          {"tf_rejected", tf.tf_rejected},
          {"tf_stamps_backwards", tf.tf_stamps_backwards},
          {"tf_buffer_clears", tf.tf_buffer_clears},
          {"master_lost", tf.master_lost},
          {"master_registrations", tf.master_registrations},
          {"stream_restarts", c.stream_restarts},
          {"odometry_restarts", c.odometry_restarts}};
}

std::vector<std::string> RosSource::warnings() const {
  std::lock_guard lock(mutex_);
  return warnings_;
}

void RosSource::interrupt() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  inbox_cv_.notify_all();
  if (node_) node_->interrupt();
}

LinkStatus RosSource::link_status() const {
  LinkStatus s;
  s.connected = node_->ok();
  const RosSourceCounts c = counts();
  s.packets = c.radar_messages;
  s.rejected = c.radar_refused;
  s.sweeps_without_pose = c.sweeps_before_first_pose + c.sweeps_tf_timeout;
  for (const auto& [name, value] : counters()) s.counters[name] = static_cast<long>(value);
  std::lock_guard lock(mutex_);
  s.last_error = last_error_;
  return s;
}

}  // namespace omni
