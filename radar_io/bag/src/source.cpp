#include "radar_io/bag/source.hpp"

#include <algorithm>
#include <limits>

namespace omni {

namespace {

// Odometry kept behind the newest odometry stamp while no sweep is waiting for it.
constexpr double kKeepPoses_s = 5.0;

std::string topic_list(const std::vector<BagTopicInfo>& topics) {
  if (topics.empty()) return "none";
  std::string s;
  for (const BagTopicInfo& t : topics)
    s += (s.empty() ? "" : ", ") + t.topic + " (" + t.datatype + ", " + std::to_string(t.messages) + " messages)";
  return s;
}

// Throws BagError unless the bag has messages of the expected type on `topic`.
bool require_topic(const BagReader& reader, const std::string& topic, const char* key, BagTopicKind kind,
                   bool required) {
  const RosMessageType& want = ros_message_type(kind);
  std::string found;
  for (const BagTopicInfo& t : reader.topics()) {
    if (t.topic != topic) continue;
    if (t.datatype == want.datatype && t.md5sum == want.md5sum && t.messages > 0) return true;
    found +=
        (found.empty() ? "" : ", ") + t.datatype + " [" + t.md5sum + "] (" + std::to_string(t.messages) + " messages)";
  }
  if (!required) return false;
  const std::string what =
      found.empty() ? "has no topic " + topic
                    : "topic " + topic + " holds " + found + ", not " + want.datatype + " [" + want.md5sum + "]";
  throw BagError(reader.path() + ": " + what + " (configuration key " + key +
                 "); the bag's topics: " + topic_list(reader.topics()));
}

bool valid_grid(const OccupancyGrid& g) {
  return std::isfinite(g.resolution_m) && g.resolution_m > 0.0 && g.width > 0 && g.height > 0 &&
         g.cells.size() == static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height) &&
         std::isfinite(g.origin_x_m) && std::isfinite(g.origin_y_m) && std::isfinite(g.origin_yaw_rad);
}

}  // namespace

BagSource::BagSource(const std::string& path, const BagOptions& options, const RadarParams& params,
                     const RangeFftOptions& fft, const RadarMount& mount)
    : options_(options),
      reader_(path, options),
      processor_(params, fft),
      T_base_radar_(mount.T_base_radar()),
      poses_(T_base_radar_),
      odom_filter_(options.odom_duplicate_window_s),
      tf_filter_(options.odom_duplicate_window_s) {
  require_topic(reader_, options.radar_topic, "bag.radar_topic", BagTopicKind::Radar, true);
  require_topic(reader_, options.odom_topic, "bag.odom_topic", BagTopicKind::Odometry, true);
  bag_has_tf_ = require_topic(reader_, options.tf_topic, "bag.tf_topic", BagTopicKind::Tf, false);
}

std::optional<Frame> BagSource::next() {
  while (true) {
    if (!ready_.empty()) {
      Frame frame = std::move(ready_.front());
      ready_.pop_front();
      return frame;
    }
    if (finished_) return std::nullopt;
    if (reader_.next(message_)) {
      handle(message_);
      release(message_.record_time_s);
    } else {
      finished_ = true;
      release(std::numeric_limits<double>::infinity());
    }
  }
}

void BagSource::handle(const BagMessage& message) {
  switch (message.kind) {
    case BagTopicKind::Radar:
      handle_echo(message.echo, message.record_time_s);
      break;
    case BagTopicKind::Odometry:
      handle_odometry(message.odometry);
      break;
    case BagTopicKind::Tf:
      handle_tf(message.transforms);
      break;
    case BagTopicKind::Map:
      handle_map(message.grid);
      break;
  }
}

void BagSource::handle_echo(const RadarEcho& echo, double record_time_s) {
  ++stats_.radar_messages;
  if (sink_) sink_->on_echo(echo);
  decoded_.clear();
  if (processor_.process(echo, decoded_) == 0) last_echo_rejection_ = processor_.decoder().last_rejection();
  for (SweepProfile& sweep : decoded_) {
    ++stats_.sweeps;
    if (last_stamp_s_ && sweep.stamp_s <= *last_stamp_s_) {
      ++stats_.sweeps_out_of_order;
      continue;
    }
    const auto at = std::upper_bound(pending_.begin(), pending_.end(), sweep.stamp_s,
                                     [](double t, const PendingSweep& p) { return t < p.sweep.stamp_s; });
    pending_.insert(at, PendingSweep{record_time_s, std::move(sweep)});
  }
}

void BagSource::handle_odometry(const OdometryRecord& odometry) {
  ++stats_.odometry_messages;
  if (odometry.frame_id != options_.odom_frame) {
    ++stats_.odometry_other_frame;
    odom_frame_seen_ = odometry.frame_id;
  }
  Iso3 T_odom_base;
  if (odom_filter_.check(odometry, T_odom_base) != PoseVerdict::Accepted) return;
  poses_.odometry().push(odometry.stamp_s, T_odom_base);
  if (sink_) sink_->on_odometry(odometry.stamp_s, T_odom_base);
}

void BagSource::handle_tf(const std::vector<TransformRecord>& transforms) {
  ++stats_.tf_messages;
  bool found = false;
  for (const TransformRecord& t : transforms) {
    if (t.frame_id != options_.map_frame || t.child_frame_id != options_.odom_frame) continue;
    found = true;
    Iso3 T_map_odom;
    if (tf_filter_.check(t, T_map_odom) != PoseVerdict::Accepted) continue;
    poses_.map_odom().push(t.stamp_s, T_map_odom);
    if (sink_) sink_->on_map_odom(t.stamp_s, T_map_odom);
  }
  if (!found) ++stats_.tf_without_map_odom;
}

void BagSource::handle_map(const OccupancyGrid& grid) {
  ++stats_.map_messages;
  if (sink_) sink_->on_map(grid);
  if (valid_grid(grid))
    lidar_ = grid;
  else
    ++stats_.maps_invalid;
}

void BagSource::release(double now_s) {
  while (!pending_.empty()) {
    PendingSweep& p = pending_.front();
    const double t = p.sweep.stamp_s;
    const bool waited_out = now_s - p.record_time_s > kPoseWait_s;
    const PoseTrack& odom = poses_.odometry();
    if (odom.empty() || t > odom.last_stamp_s()) {
      if (!waited_out) break;
      ++(odom.empty() ? stats_.sweeps_before_first_pose : stats_.sweeps_after_last_pose);
      pending_.pop_front();
      continue;
    }
    if (t < odom.first_stamp_s()) {
      ++stats_.sweeps_before_first_pose;
      pending_.pop_front();
      continue;
    }
    const PoseTrack& correction = poses_.map_odom();
    if (bag_has_tf_ && !waited_out && (correction.empty() || t > correction.last_stamp_s())) break;
    emit(p, *poses_.T_map_base(t));
    pending_.pop_front();
  }
  double keep_from = last_stamp_s_.value_or(-std::numeric_limits<double>::infinity());
  if (pending_.empty() && !poses_.odometry().empty())
    keep_from = std::max(keep_from, poses_.odometry().last_stamp_s() - kKeepPoses_s);
  poses_.forget_before(keep_from);
}

void BagSource::emit(PendingSweep& pending, const Iso3& T_map_base) {
  Frame frame;
  frame.stamp_s = pending.sweep.stamp_s;
  frame.T_world_base = T_map_base;
  frame.profile = std::move(pending.sweep.profile);
  ready_.push_back(std::move(frame));
  ++stats_.sweeps_mapped;
  mileage_.add(T_map_base * T_base_radar_);
  stats_.radar_mileage_m = mileage_.mileage_m();
  if (!first_stamp_s_) first_stamp_s_ = pending.sweep.stamp_s;
  last_stamp_s_ = pending.sweep.stamp_s;
}

double BagSource::data_seconds() const {
  return first_stamp_s_ ? *last_stamp_s_ - *first_stamp_s_ : 0.0;
}

bool BagSource::attach_recorder(RecordSink* sink) {
  sink_ = sink;
  return true;
}

}  // namespace omni
