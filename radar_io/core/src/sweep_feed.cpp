#include "radar_io/core/sweep_feed.hpp"

#include <algorithm>
#include <stdexcept>

namespace omni {

EchoSweepFeed::EchoSweepFeed(std::unique_ptr<EchoFeed> echoes, EchoToSweeps to_sweeps)
    : echoes_(std::move(echoes)), to_sweeps_(std::move(to_sweeps)) {
  if (!echoes_ || !to_sweeps_) throw std::invalid_argument("EchoSweepFeed: needs an echo feed and a decoder");
}

std::optional<StampedSweep> EchoSweepFeed::next() {
  while (pending_.empty()) {
    std::optional<RadarEcho> echo = echoes_->next_echo();
    if (!echo) return std::nullopt;
    if (record_) record_->on_echo(*echo);  // as received, rejected ones too
    std::string error;
    if (!to_sweeps_(*echo, pending_, error)) {
      pending_.clear();
      std::lock_guard lock(mutex_);
      ++echoes_rejected_;
      last_error_ = "echo at " + std::to_string(echo->stamp_s) + " s rejected: " + error;
      continue;
    }
    std::reverse(pending_.begin(), pending_.end());
  }
  StampedSweep s = std::move(pending_.back());
  pending_.pop_back();
  return s;
}

LinkStatus EchoSweepFeed::link_status() const {
  LinkStatus s = echoes_->link_status();
  std::lock_guard lock(mutex_);
  s.counters["echoes_rejected"] = echoes_rejected_;
  s.rejected += echoes_rejected_;
  if (!last_error_.empty() && s.last_error.empty()) s.last_error = last_error_;
  return s;
}

}  // namespace omni
