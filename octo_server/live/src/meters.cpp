#include "octo_server/live/meters.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace omni {
namespace {

// Nearest-rank percentile of sorted values (non-empty).
double nearest_rank(const std::vector<double>& sorted, double p) {
  const auto n = static_cast<double>(sorted.size());
  const auto rank = static_cast<std::size_t>(std::max(1.0, std::ceil(p * n)));
  return sorted[std::min(rank, sorted.size()) - 1];
}

long long tenth_of(RateMeter::Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::milliseconds>(t.time_since_epoch()).count() / 100;
}

}  // namespace

LatencyWindow::LatencyWindow(std::size_t capacity) {
  if (capacity == 0) throw std::invalid_argument("LatencyWindow: capacity must be > 0");
  ring_s_.reserve(capacity);
}

void LatencyWindow::add(double latency_s) {
  std::lock_guard lock(mutex_);
  if (ring_s_.size() < ring_s_.capacity()) {
    ring_s_.push_back(latency_s);
  } else {
    ring_s_[next_] = latency_s;
    next_ = (next_ + 1) % ring_s_.size();
  }
  ++total_;
}

LatencySummary LatencyWindow::summary() const {
  std::vector<double> v;
  LatencySummary s;
  {
    std::lock_guard lock(mutex_);
    v = ring_s_;
    s.total = total_;
  }
  s.samples = static_cast<long>(v.size());
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.p50_ms = 1e3 * nearest_rank(v, 0.50);
  s.p95_ms = 1e3 * nearest_rank(v, 0.95);
  s.p99_ms = 1e3 * nearest_rank(v, 0.99);
  s.max_ms = 1e3 * v.back();
  return s;
}

void LatencyWindow::clear() {
  std::lock_guard lock(mutex_);
  ring_s_.clear();
  next_ = 0;
  total_ = 0;
}

RateMeter::RateMeter(double window_s) : window_s_(window_s) {
  if (!(window_s > 0.0)) throw std::invalid_argument("RateMeter: window_s must be > 0");
}

void RateMeter::add(Clock::time_point t, long n) {
  std::lock_guard lock(mutex_);
  if (!first_) first_ = t;
  const long long tenth = tenth_of(t);
  if (!buckets_.empty() && buckets_.back().tenth == tenth) {
    buckets_.back().count += n;
  } else {
    buckets_.push_back({tenth, n});
  }
  const auto keep = static_cast<long long>(std::ceil(window_s_ * 10.0)) + 1;
  while (!buckets_.empty() && buckets_.front().tenth < tenth - keep) buckets_.pop_front();
}

double RateMeter::per_second(Clock::time_point now) const {
  std::lock_guard lock(mutex_);
  if (!first_) return 0.0;
  const long long from = tenth_of(now) - static_cast<long long>(std::llround(window_s_ * 10.0));
  long sum = 0;
  for (const Bucket& b : buckets_)
    if (b.tenth > from) sum += b.count;
  const double span_s = std::min(window_s_, std::chrono::duration<double>(now - *first_).count());
  return span_s > 0.0 ? static_cast<double>(sum) / span_s : 0.0;
}

}  // namespace omni
