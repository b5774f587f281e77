#include "octo_server/run/frame_reader.hpp"

#include <ctime>
#include <stdexcept>
#include <string>
#include <utility>

namespace omni {

FrameReader::FrameReader(Source& source, int threads, std::size_t queue_frames)
    : source_(source), threads_(threads), capacity_(queue_frames == 0 ? 1 : queue_frames) {
  if (threads != 1 && threads != 2)
    throw std::invalid_argument("offline.threads: must be 1 or 2, not " + std::to_string(threads));
  if (threads_ == 2) reader_ = std::jthread([this](std::stop_token stop) { read_ahead(stop); });
}

FrameReader::~FrameReader() {
  stop();
}

void FrameReader::read_ahead(std::stop_token stop) {
  std::exception_ptr error;
  try {
    while (!stop.stop_requested()) {
      std::optional<Frame> frame = source_.next();
      if (!frame) break;
      ReadFrame item{std::move(*frame), source_.progress(), source_.data_seconds()};
      std::unique_lock lock(mutex_);
      if (!not_full_.wait(lock, stop, [&] { return queue_.size() < capacity_; })) break;
      queue_.push_back(std::move(item));
      lock.unlock();
      not_empty_.notify_one();
    }
  } catch (...) {
    error = std::current_exception();
  }
  timespec cpu{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu);
  {
    std::lock_guard lock(mutex_);
    ended_ = true;
    error_ = error;
    reader_cpu_s_ = static_cast<double>(cpu.tv_sec) + 1e-9 * static_cast<double>(cpu.tv_nsec);
  }
  not_empty_.notify_all();
}

std::optional<ReadFrame> FrameReader::next() {
  if (stopped_) return std::nullopt;
  if (threads_ == 1) {
    std::optional<Frame> frame = source_.next();
    if (!frame) return std::nullopt;
    return ReadFrame{std::move(*frame), source_.progress(), source_.data_seconds()};
  }
  std::unique_lock lock(mutex_);
  not_empty_.wait(lock, [&] { return !queue_.empty() || ended_; });
  if (queue_.empty()) {
    if (error_) {
      std::exception_ptr error = std::exchange(error_, nullptr);
      lock.unlock();
      stop();
      std::rethrow_exception(error);
    }
    return std::nullopt;
  }
  ReadFrame item = std::move(queue_.front());
  queue_.pop_front();
  lock.unlock();
  not_full_.notify_one();
  return item;
}

void FrameReader::stop() {
  stopped_ = true;
  if (reader_.joinable()) {
    reader_.request_stop();  // wakes a wait on not_full_ (condition_variable_any with the token)
    reader_.join();
  }
  std::lock_guard lock(mutex_);
  queue_.clear();
}

}  // namespace omni
