#include "radar_io/link/posed_source.hpp"

#include <algorithm>
#include <stdexcept>

namespace omni {

void PosedSource::LockedSink::on_echo(const RadarEcho& echo) {
  std::lock_guard lock(mutex);
  if (target) target->on_echo(echo);
}
void PosedSource::LockedSink::on_odometry(double stamp_s, const Iso3& T_odom_base) {
  std::lock_guard lock(mutex);
  if (target) target->on_odometry(stamp_s, T_odom_base);
}
void PosedSource::LockedSink::on_map_odom(double stamp_s, const Iso3& T_map_odom) {
  std::lock_guard lock(mutex);
  if (target) target->on_map_odom(stamp_s, T_map_odom);
}

PosedSource::PosedSource(std::unique_ptr<SweepFeed> feed, const std::string& poses_uri, PoseMatchOptions match,
                         std::size_t max_queued_sweeps)
    : PosedSource(
          std::move(feed), [&](PoseStream& stream) { return std::make_unique<PoseInput>(poses_uri, stream); }, match,
          max_queued_sweeps) {}

PosedSource::PosedSource(std::unique_ptr<SweepFeed> feed, const PoseProviderFactory& make_poses, PoseMatchOptions match,
                         std::size_t max_queued_sweeps)
    : feed_(std::move(feed)), max_queued_(std::max<std::size_t>(1, max_queued_sweeps)), poses_(match) {
  if (!feed_) throw std::invalid_argument("PosedSource: no sweep feed");
  input_ = make_poses(poses_);
}

PosedSource::~PosedSource() {
  interrupt();
  if (reader_.joinable()) reader_.join();
  input_.reset();  // joins the reader before poses_ goes
}

void PosedSource::acquire() {
  while (!stop_) {
    std::optional<StampedSweep> sweep = feed_->next();
    const auto at = std::chrono::steady_clock::now();
    std::lock_guard lock(mutex_);
    if (!sweep) {
      feed_ended_ = true;
      queued_cv_.notify_all();
      return;
    }
    queue_.push_back({std::move(*sweep), at});
    while (queue_.size() > max_queued_) {
      queue_.pop_front();
      ++queue_dropped_;
    }
    queued_cv_.notify_all();
  }
  std::lock_guard lock(mutex_);
  feed_ended_ = true;
  queued_cv_.notify_all();
}

bool PosedSource::attach_recorder(RecordSink* sink) {
  if (reader_.joinable()) return false;  // only before the first next()
  if (!feed_->attach_recorder(sink ? &record_ : nullptr)) return false;
  std::lock_guard lock(record_.mutex);
  record_.target = sink;
  return true;
}

std::optional<Frame> PosedSource::next() {
  if (!reader_.joinable() && !stop_) reader_ = std::thread([this] { acquire(); });
  while (!stop_) {
    StampedSweep sweep;
    std::chrono::steady_clock::time_point at;
    {
      std::unique_lock lock(mutex_);
      queued_cv_.wait(lock, [&] { return stop_ || !queue_.empty() || feed_ended_; });
      if (queue_.empty()) return std::nullopt;  // stopped, or the feed has ended
      sweep = std::move(queue_.front().sweep);
      at = queue_.front().at;
      queue_.pop_front();
    }
    Frame frame;
    const PoseMatch m = poses_.wait_for(sweep.stamp_s, frame.T_world_base, &stop_);
    std::lock_guard lock(mutex_);
    if (m == PoseMatch::BeforeFirst) ++before_first_;
    if (m == PoseMatch::Gap) ++in_gap_;
    if (m == PoseMatch::NotYet && !stop_) ++timed_out_;
    if (m != PoseMatch::Found) continue;
    frame.stamp_s = sweep.stamp_s;
    frame.received_at = at;
    record_.on_odometry(frame.stamp_s, frame.T_world_base);
    frame.sensor_index = sweep.sensor_index;
    frame.profile = std::move(sweep.profile);
    if (!any_) first_stamp_s_ = frame.stamp_s;
    any_ = true;
    last_stamp_s_ = frame.stamp_s;
    return frame;
  }
  return std::nullopt;
}

double PosedSource::data_seconds() const {
  std::lock_guard lock(mutex_);
  return any_ ? last_stamp_s_ - first_stamp_s_ : 0.0;
}

std::string PosedSource::describe() const {
  return feed_->describe() + " + poses " + input_->uri();
}

void PosedSource::interrupt() {
  stop_ = true;
  feed_->request_stop();
  std::lock_guard lock(mutex_);
  queued_cv_.notify_all();
}

LinkStatus PosedSource::link_status() const {
  LinkStatus s = feed_->link_status();
  const LinkStatus p = input_->link_status();
  for (const auto& [name, value] : p.counters) s.counters[name] = value;
  s.counters["pose_input_connected"] = p.connected ? 1 : 0;
  s.counters["pose_input_reconnects"] = p.reconnects;
  if (s.last_error.empty()) s.last_error = p.last_error;
  std::lock_guard lock(mutex_);
  s.counters["sweeps_before_first_pose"] = before_first_;
  s.counters["sweeps_in_pose_gap"] = in_gap_;
  s.counters["sweeps_pose_timeout"] = timed_out_;
  s.counters["sweeps_dropped_queue_full"] = queue_dropped_;
  s.sweeps_without_pose += before_first_ + in_gap_ + timed_out_;
  return s;
}

}  // namespace omni
