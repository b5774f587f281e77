#include "radar_io/pose/stream.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace omni {
namespace {

StampedTransform record_of(const PoseSample& p) {
  StampedTransform r;
  r.stamp_s = p.stamp_s;
  r.frame_id = p.frame_id;
  r.child_frame_id = "base_footprint";
  r.position = p.p_frame_base;
  r.orientation = p.q_frame_base;
  return r;
}

}  // namespace

PoseStream::PoseStream(PoseMatchOptions options)
    : options_(options), filter_(options.duplicate_window_s >= 0.0 ? options.duplicate_window_s : 0.0) {
  if (!(options_.max_gap_s > 0.0) || !(options_.wait_s >= 0.0) || !(options_.keep_s > 0.0) ||
      !(options_.duplicate_window_s >= 0.0))
    throw std::invalid_argument("pose matching: max_gap_s and keep_s must be > 0, wait_s and duplicate_window_s >= 0");
}

bool PoseStream::add(const PoseSample& pose) {
  {
    std::lock_guard lock(mutex_);
    if (stats_.frame_id.empty()) stats_.frame_id = pose.frame_id;
    if (pose.frame_id != stats_.frame_id) {
      ++stats_.wrong_frame;
      return false;
    }
    Iso3 T;
    switch (filter_.check(record_of(pose), T)) {
      case PoseVerdict::Repeat:
        ++stats_.duplicates;
        return false;
      case PoseVerdict::Invalid:
      case PoseVerdict::NotIncreasing:
        ++stats_.out_of_order;
        return false;
      case PoseVerdict::Accepted:
        break;
    }
    track_.push(pose.stamp_s, T);
    stamps_s_.push_back(pose.stamp_s);
    // Keep keep_s behind the newest pose (PoseTrack keeps the last sample at or before the cut).
    const double cut_s = pose.stamp_s - options_.keep_s;
    track_.forget_before(cut_s);
    while (stamps_s_.size() >= 2 && stamps_s_[1] <= cut_s) stamps_s_.pop_front();
    ++stats_.accepted;
    stats_.newest_stamp_s = pose.stamp_s;
  }
  added_.notify_all();
  return true;
}

PoseMatch PoseStream::lookup_locked(double t_s, Iso3& T_frame_base) const {
  if (track_.empty() || t_s > track_.last_stamp_s()) return PoseMatch::NotYet;
  if (t_s < track_.first_stamp_s()) return PoseMatch::BeforeFirst;
  // The stamps around t_s: the first at or after it and the one before.
  const auto after = std::lower_bound(stamps_s_.begin(), stamps_s_.end(), t_s);
  if (*after != t_s && *after - *(after - 1) > options_.max_gap_s) return PoseMatch::Gap;
  T_frame_base = *track_.at(t_s);
  return PoseMatch::Found;
}

PoseMatch PoseStream::lookup(double t_s, Iso3& T_frame_base) const {
  std::lock_guard lock(mutex_);
  return lookup_locked(t_s, T_frame_base);
}

PoseMatch PoseStream::wait_for(double t_s, Iso3& T_frame_base, const std::atomic<bool>* stop) {
  using Clock = std::chrono::steady_clock;
  const auto deadline =
      Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options_.wait_s));
  std::unique_lock lock(mutex_);
  while (true) {
    const PoseMatch m = lookup_locked(t_s, T_frame_base);
    if (m != PoseMatch::NotYet || closed_ || (stop && stop->load())) return m;
    // Wake at least every 50 ms to notice *stop.
    const auto wake = std::min(deadline, Clock::now() + std::chrono::milliseconds(50));
    if (added_.wait_until(lock, wake) == std::cv_status::timeout && Clock::now() >= deadline)
      return lookup_locked(t_s, T_frame_base);
  }
}

void PoseStream::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  added_.notify_all();
}

PoseStreamStats PoseStream::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

}  // namespace omni
