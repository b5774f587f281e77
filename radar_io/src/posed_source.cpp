#include "radar_io/posed_source.hpp"

#include <stdexcept>

namespace omni {

PosedSource::PosedSource(std::unique_ptr<SweepFeed> feed, const std::string& poses_uri, PoseMatchOptions match)
    : feed_(std::move(feed)), poses_(match) {
  if (!feed_) throw std::invalid_argument("PosedSource: no sweep feed");
  input_ = std::make_unique<PoseInput>(poses_uri, poses_);
}

PosedSource::~PosedSource() {
  interrupt();
  input_.reset();  // joins the reader before poses_ goes
}

std::optional<Frame> PosedSource::next() {
  while (!stop_) {
    std::optional<StampedSweep> sweep = feed_->next();
    if (!sweep) return std::nullopt;
    Frame frame;
    const PoseMatch m = poses_.wait_for(sweep->stamp_s, frame.T_world_base, &stop_);
    std::lock_guard lock(mutex_);
    if (m == PoseMatch::BeforeFirst) ++before_first_;
    if (m == PoseMatch::Gap) ++in_gap_;
    if (m == PoseMatch::NotYet && !stop_) ++timed_out_;
    if (m != PoseMatch::Found) continue;
    frame.stamp_s = sweep->stamp_s;
    if (record_) record_->on_odometry(frame.stamp_s, frame.T_world_base);
    frame.sensor_index = sweep->sensor_index;
    frame.profile = std::move(sweep->profile);
    if (!any_) first_stamp_s_ = frame.stamp_s;
    any_ = true;
    last_stamp_s_ = frame.stamp_s;
    return frame;
  }
  return std::nullopt;
}

bool PosedSource::attach_recorder(RecordSink* sink) {
  if (!feed_->attach_recorder(sink)) return false;
  record_ = sink;
  return true;
}

double PosedSource::data_seconds() const {
  std::lock_guard lock(mutex_);
  return any_ ? last_stamp_s_ - first_stamp_s_ : 0.0;
}

std::string PosedSource::describe() const { return feed_->describe() + " + poses " + input_->uri(); }

void PosedSource::interrupt() {
  stop_ = true;
  feed_->request_stop();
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
  s.sweeps_without_pose += before_first_ + in_gap_ + timed_out_;
  return s;
}

}  // namespace omni
