#include "octo_server/live/queue.hpp"

#include <algorithm>
#include <stdexcept>

namespace omni {

FrameQueue::FrameQueue(std::size_t capacity, std::size_t wake_batch, std::chrono::steady_clock::duration hold)
    : capacity_(capacity), wake_batch_(wake_batch), hold_(hold) {
  if (capacity < 1) throw std::invalid_argument("live.queue_frames must be at least 1");
  if (wake_batch < 1) throw std::invalid_argument("live.wake_batch_frames must be at least 1");
}

bool FrameQueue::push(QueuedFrame item, bool drop_oldest) {
  {
    std::unique_lock lock(mutex_);
    if (!drop_oldest) not_full_.wait(lock, [&] { return closed_ || items_.size() < capacity_; });
    if (closed_) return false;
    while (items_.size() >= capacity_) {
      items_.pop_front();
      ++dropped_;
    }
    items_.push_back(std::move(item));
    high_water_ = std::max(high_water_, items_.size());
    // The consumer sleeps timed (its hold) unless the queue stayed empty for a whole hold: wake
    // it only from that untimed sleep or when a batch is complete, not per frame.
    if (draining_ || !(waiting_untimed_ || items_.size() == wake_batch_)) return true;
  }
  not_empty_.notify_one();
  return true;
}

std::optional<QueuedFrame> FrameQueue::pop() {
  std::optional<QueuedFrame> out;
  {
    std::unique_lock lock(mutex_);
    bool rested = false;  // waited one hold on an empty queue already
    for (;;) {
      if (items_.empty()) {
        draining_ = false;
        if (closed_) return std::nullopt;
        if (hold_ > std::chrono::steady_clock::duration::zero() && !rested) {
          // Frames come back to back while a stream runs: wait a hold for them before
          // sleeping until a push wakes us.
          not_empty_.wait_for(lock, hold_);
          rested = true;
          continue;
        }
        waiting_untimed_ = true;
        not_empty_.wait(lock);
        waiting_untimed_ = false;
        continue;
      }
      const auto release = items_.front().arrival + hold_;
      if (draining_ || closed_ || items_.size() >= wake_batch_ || std::chrono::steady_clock::now() >= release) break;
      not_empty_.wait_until(lock, release);
    }
    draining_ = true;  // take frames as they come until the queue runs dry
    out = std::move(items_.front());
    items_.pop_front();
  }
  not_full_.notify_one();
  return out;
}

void FrameQueue::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  not_empty_.notify_all();
  not_full_.notify_all();
}

std::size_t FrameQueue::depth() const {
  std::lock_guard lock(mutex_);
  return items_.size();
}

long FrameQueue::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

std::size_t FrameQueue::high_water() const {
  std::lock_guard lock(mutex_);
  return high_water_;
}

}  // namespace omni
