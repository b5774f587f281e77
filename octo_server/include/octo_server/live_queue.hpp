#pragma once
// The bounded queue of whole frames between the live source thread and the mapping thread. When
// it is full, a live push drops the OLDEST queued frame (counted): mapping falls behind by whole
// sweeps, never partial ones, and always works on the most recent data.

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>

#include "radar_io/types.hpp"

namespace omni {

struct QueuedFrame {
  Frame frame;
  std::chrono::steady_clock::time_point arrival;  // when the source delivered it
};

class FrameQueue {
 public:
  // Throws std::invalid_argument for capacity < 1.
  explicit FrameQueue(std::size_t capacity);

  // Appends a frame. When full: drop_oldest = true removes the oldest frame (counted in
  // dropped()); false waits until there is room or the queue is closed. Returns false (frame not
  // queued) once closed.
  bool push(QueuedFrame item, bool drop_oldest);

  // The oldest frame; waits until there is one. std::nullopt once closed and empty.
  std::optional<QueuedFrame> pop();

  // No more pushes; pop() drains what is left, then returns std::nullopt. Wakes every waiter.
  void close();

  std::size_t depth() const;
  std::size_t capacity() const { return capacity_; }
  long dropped() const;
  // Most frames queued at once so far.
  std::size_t high_water() const;

 private:
  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable not_empty_, not_full_;
  std::deque<QueuedFrame> items_;
  bool closed_ = false;
  long dropped_ = 0;
  std::size_t high_water_ = 0;
};

}  // namespace omni
