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

#include "radar_io/core/types.hpp"

namespace omni {

struct QueuedFrame {
  Frame frame;
  std::chrono::steady_clock::time_point arrival;  // when the source delivered it
  bool flush = false;                             // no frame: flush the pipeline here (LiveMapper::request_flush)
};

class FrameQueue {
 public:
  // Throws std::invalid_argument for capacity < 1 or wake_batch < 1. An idle consumer is woken
  // once `wake_batch` frames are queued or the oldest has waited `hold` since its arrival, then
  // takes frames until the queue is empty: at high rates a wake-up serves a batch instead of
  // one frame (two context switches per frame on one core). A consumer that finds the queue
  // empty first waits one hold for more (no wake-up needed) and only then sleeps until a push
  // wakes it: at most 2 holds more latency. wake_batch 1 (or hold 0) wakes it for every frame.
  explicit FrameQueue(std::size_t capacity, std::size_t wake_batch = 1,
                      std::chrono::steady_clock::duration hold = std::chrono::steady_clock::duration::zero());

  // Appends a frame. When full: drop_oldest = true removes the oldest frame (counted in
  // dropped()); false waits until there is room or the queue is closed. Returns false (frame not
  // queued) once closed.
  bool push(QueuedFrame item, bool drop_oldest);

  // The oldest frame; waits until there is one (and, when idle, for the batch or the hold as
  // above). std::nullopt once closed and empty.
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
  bool draining_ = false;         // the consumer was released and takes frames until the queue is empty
  bool waiting_untimed_ = false;  // the consumer sleeps until a push wakes it
  const std::size_t wake_batch_;
  const std::chrono::steady_clock::duration hold_;
  long dropped_ = 0;
  std::size_t high_water_ = 0;
};

}  // namespace omni
