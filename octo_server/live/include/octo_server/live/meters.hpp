#pragma once
// Measurements of the live server for GET /status: latency percentiles over recent sweeps and
// event rates over the last seconds. Thread-safe: the mapping thread adds, HTTP threads read.

#include <chrono>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>
#include <vector>

namespace omni {

struct LatencySummary {
  long samples = 0;                                               // latencies in the window (at most its capacity)
  long total = 0;                                                 // latencies ever added
  double p50_ms = 0.0, p95_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;  // over the window; 0 if empty
};

// Nearest-rank percentiles (the smallest value with at least p of the samples at or below it) of
// the most recent `capacity` latencies.
class LatencyWindow {
 public:
  // Throws std::invalid_argument for capacity 0.
  explicit LatencyWindow(std::size_t capacity = 8192);
  void add(double latency_s);
  LatencySummary summary() const;
  void clear();

 private:
  mutable std::mutex mutex_;
  std::vector<double> ring_s_;
  std::size_t next_ = 0;
  long total_ = 0;
};

// Events per second over the last window_s seconds (or since the first event, when sooner).
class RateMeter {
 public:
  using Clock = std::chrono::steady_clock;
  // Throws std::invalid_argument unless window_s > 0.
  explicit RateMeter(double window_s = 5.0);
  void add(Clock::time_point t, long n = 1);
  double per_second(Clock::time_point now) const;

 private:
  struct Bucket {
    long long tenth;  // tenths of a second since the clock's epoch
    long count;
  };
  double window_s_;
  mutable std::mutex mutex_;
  std::deque<Bucket> buckets_;
  std::optional<Clock::time_point> first_;
};

}  // namespace omni
