#include "radar_io/link/tcp_source.hpp"

#include <algorithm>
#include <thread>

namespace omni {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kPollS = 0.1;  // reads wake this often to notice interrupt()

}  // namespace

TcpSource::TcpSource(net::Endpoint endpoint, TcpSourceOptions options, EchoToSweeps to_sweeps)
    : endpoint_(std::move(endpoint)),
      options_(options),
      to_sweeps_(std::move(to_sweeps)),
      poses_(options.pose_match),
      buffer_(256 * 1024),
      backoff_s_(options.reconnect_min_s) {}

std::optional<Frame> TcpSource::next() {
  while (!stop_) {
    if (!ready_.empty()) {
      Frame f = std::move(ready_.front());
      ready_.pop_front();
      std::lock_guard lock(mutex_);
      if (!first_stamp_s_) first_stamp_s_ = f.stamp_s;
      last_stamp_s_ = f.stamp_s;
      return f;
    }
    if (ended_) {
      resolve_pending(true);
      if (ready_.empty()) return std::nullopt;
      continue;
    }
    if (!socket_.valid() && !connect()) continue;
    read_some();
    resolve_pending(false);
  }
  return std::nullopt;
}

bool TcpSource::pause(double seconds) {
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
  while (!stop_ && Clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  return !stop_;
}

bool TcpSource::connect() {
  std::string error;
  socket_ = net::connect_tcp(endpoint_, options_.connect_timeout_s, error);
  if (!socket_.valid()) {
    {
      std::lock_guard lock(mutex_);
      status_.last_error = describe() + ": " + error;
    }
    pause(backoff_s_);
    backoff_s_ = std::min(backoff_s_ * 2.0, options_.reconnect_max_s);
    return false;
  }
  decoder_.reset();
  last_data_ = Clock::now();
  backoff_s_ = options_.reconnect_min_s;
  std::lock_guard lock(mutex_);
  status_.connected = true;
  if (ever_connected_) ++status_.reconnects;
  ever_connected_ = true;
  return true;
}

void TcpSource::lose_connection(const std::string& why) {
  socket_.close();
  std::lock_guard lock(mutex_);
  status_.connected = false;
  ++status_.disconnects;
  status_.last_error = describe() + ": connection lost (" + why + ")";
}

void TcpSource::read_some() {
  std::size_t n = 0;
  std::string error;
  const net::IoStatus st = net::receive_some(socket_, buffer_, kPollS, n, error);
  if (st == net::IoStatus::Timeout) {
    const double silent_s = std::chrono::duration<double>(Clock::now() - last_data_).count();
    if (options_.idle_timeout_s > 0 && silent_s > options_.idle_timeout_s)
      lose_connection("no data for " + std::to_string(silent_s) + " s: peer gone without closing?");
    return;
  }
  if (st == net::IoStatus::Closed || st == net::IoStatus::Error) {
    lose_connection(st == net::IoStatus::Closed ? "closed by the peer" : error);
    return;
  }
  last_data_ = Clock::now();
  decoder_.feed({buffer_.data(), n});
  while (!ended_) {
    std::optional<wire::Packet> packet = decoder_.next();
    if (!packet) break;
    take(std::move(*packet));
  }
  std::lock_guard lock(mutex_);
  decoder_stats_ = decoder_.stats();
}

void TcpSource::take(wire::Packet&& packet) {
  const auto now = Clock::now();
  if (auto* pose = std::get_if<PoseSample>(&packet)) {
    if (record_) record_->on_odometry(pose->stamp_s, pose->T_frame_base());
    poses_.add(*pose);
  } else if (auto* sweep = std::get_if<wire::SweepPacket>(&packet)) {
    if (record_) {
      std::lock_guard lock(mutex_);
      ++sweeps_not_recorded_;
    }
    pending_.push_back({StampedSweep{sweep->stamp_s, sweep->sensor_index, std::move(sweep->profile)}, now});
  } else if (auto* echo = std::get_if<RadarEcho>(&packet)) {
    if (record_) record_->on_echo(*echo);
    std::string error = "echo packets need the raw decoder, which this source was not given";
    echo_sweeps_.clear();
    if (to_sweeps_ && to_sweeps_(*echo, echo_sweeps_, error)) {
      for (StampedSweep& s : echo_sweeps_) pending_.push_back({std::move(s), now});
    } else {
      std::lock_guard lock(mutex_);
      ++echo_rejected_;
      status_.last_error = describe() + ": echo at " + std::to_string(echo->stamp_s) + " s rejected: " + error;
    }
  } else {  // end of stream: the sender closes the link
    ended_ = true;
    socket_.close();
    std::lock_guard lock(mutex_);
    status_.connected = false;
  }
  while (pending_.size() > options_.max_pending_sweeps) drop_pending(overflow_);
}

void TcpSource::drop_pending(long& counter) {
  pending_.pop_front();
  std::lock_guard lock(mutex_);
  ++counter;
}

void TcpSource::resolve_pending(bool final) {
  const auto wait =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.pose_match.wait_s));
  while (!pending_.empty()) {
    Pending& p = pending_.front();
    Frame frame;
    const PoseMatch m = poses_.lookup(p.sweep.stamp_s, frame.T_world_base);
    if (m == PoseMatch::Found) {
      frame.stamp_s = p.sweep.stamp_s;
      frame.received_at = p.arrived;
      frame.sensor_index = p.sweep.sensor_index;
      frame.profile = std::move(p.sweep.profile);
      ready_.push_back(std::move(frame));
      pending_.pop_front();
    } else if (m == PoseMatch::BeforeFirst) {
      drop_pending(before_first_);
    } else if (m == PoseMatch::Gap) {
      drop_pending(in_gap_);
    } else if (final || Clock::now() - p.arrived > wait) {
      drop_pending(timed_out_);
    } else {
      break;  // later sweeps wait behind this one
    }
  }
}

double TcpSource::data_seconds() const {
  std::lock_guard lock(mutex_);
  return first_stamp_s_ ? last_stamp_s_ - *first_stamp_s_ : 0.0;
}

LinkStatus TcpSource::link_status() const {
  const PoseStreamStats p = poses_.stats();
  std::lock_guard lock(mutex_);
  LinkStatus s = status_;
  s.packets = decoder_stats_.packets;
  s.rejected = decoder_stats_.rejected + echo_rejected_;
  for (const auto& [reason, count] : decoder_stats_.reject_reasons) s.counters["reject: " + reason] = count;
  if (echo_rejected_ > 0) s.counters["reject: echo not decoded"] = echo_rejected_;
  s.counters["skipped_bytes"] = decoder_stats_.skipped_bytes;
  if (record_) s.counters["sweeps_not_recorded"] = sweeps_not_recorded_;
  s.counters["sequence_gaps"] = decoder_stats_.sequence_gaps;
  s.counters["poses"] = p.accepted;
  s.counters["poses_duplicate"] = p.duplicates;
  s.counters["poses_out_of_order"] = p.out_of_order;
  s.counters["poses_wrong_frame"] = p.wrong_frame;
  s.counters["sweeps_before_first_pose"] = before_first_;
  s.counters["sweeps_in_pose_gap"] = in_gap_;
  s.counters["sweeps_pose_timeout"] = timed_out_;
  s.counters["sweeps_pending_overflow"] = overflow_;
  s.sweeps_without_pose = before_first_ + in_gap_ + timed_out_ + overflow_;
  if (!decoder_stats_.last_reject.empty() && s.last_error.empty())
    s.last_error = "rejected packet at " + decoder_stats_.last_reject;
  return s;
}

}  // namespace omni
