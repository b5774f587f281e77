#pragma once
// The frames of an offline run's source, read on the caller's thread or ahead of it on a second
// one (offline.threads): the source's decoding and range transform then overlap the mapping.
// Frames come out in the source's order either way, so the map does not depend on it.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "radar_io/core/source.hpp"

namespace omni {

// A frame with the source's progress and data seconds as they were when it was read (the
// source itself is busy with later frames by the time the mapping sees it).
struct ReadFrame {
  Frame frame;
  double progress = -1.0;
  double data_seconds = 0.0;
};

class FrameReader {
 public:
  // threads 1: next() calls source.next() itself. threads 2: a reading thread calls it ahead,
  // holding at most queue_frames frames. The source must outlive the reader and must not be used
  // by others until the reader is destroyed (or next() returned nullopt or threw).
  FrameReader(Source& source, int threads, std::size_t queue_frames = 256);
  ~FrameReader();  // stops the reading thread and joins it
  FrameReader(const FrameReader&) = delete;
  FrameReader& operator=(const FrameReader&) = delete;

  // The next frame in the source's order; nullopt once the source has ended. An exception the
  // source threw is rethrown here, after every frame read before it has been handed out.
  std::optional<ReadFrame> next();
  // Stops reading ahead and joins the reading thread (frames still queued are dropped); next()
  // then returns nullopt. Idempotent.
  void stop();

  int threads() const { return threads_; }
  // CPU seconds the reading thread used (threads 2), once it has ended (after next() returned
  // nullopt or threw, or stop()); 0 before and with one thread. For radar_bench.
  double reader_cpu_s() const { return reader_cpu_s_; }

 private:
  void read_ahead(std::stop_token stop);

  Source& source_;
  int threads_;
  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable_any not_empty_, not_full_;
  std::deque<ReadFrame> queue_;
  bool ended_ = false;        // the reading thread has finished (end, error or stop)
  std::exception_ptr error_;  // what the source threw
  bool stopped_ = false;
  double reader_cpu_s_ = 0.0;
  std::jthread reader_;
};

}  // namespace omni
