#include "octo_server/live/mapper.hpp"
#include "octo_server/config/app_config.hpp"

#include <stdexcept>

namespace omni {
namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

const char* to_string(SourceState state) {
  switch (state) {
    case SourceState::Running:
      return "running";
    case SourceState::Ended:
      return "ended";
    case SourceState::Failed:
      return "failed";
    case SourceState::Stopped:
      return "stopped";
  }
  return "?";
}

LiveMapper::LiveMapper(const AppConfig& config, Source& source, LiveMap& map, bool realtime)
    : config_(config),
      source_(source),
      live_(dynamic_cast<LiveSource*>(&source)),
      map_(map),
      realtime_(realtime),
      pipeline_(pipeline_options(config), map.unguarded()),
      queue_(static_cast<std::size_t>(config.live.queue_frames),
             static_cast<std::size_t>(config.live.wake_batch_frames),
             std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                 std::chrono::duration<double, std::milli>(config.live.wake_hold_ms))),
      created_(Clock::now()) {}

LiveMapper::~LiveMapper() {
  stop();
}

void LiveMapper::start() {
  std::lock_guard lock(mutex_);
  if (started_) return;
  started_ = true;
  mapper_ = std::thread([this] { map_loop(); });
  reader_ = std::thread([this] { read_loop(); });
}

void LiveMapper::stop() {
  {
    std::lock_guard lock(mutex_);
    if (!started_ || stopped_) return;
    stopped_ = true;
  }
  stop_ = true;
  if (live_) live_->interrupt();
  reader_.join();  // closes the queue on its way out
  mapper_.join();  // maps what is queued, then flushes the pipeline
}

void LiveMapper::read_loop() {
  std::optional<double> first_stamp_s;
  Clock::time_point t0;
  SourceState end_state = SourceState::Stopped;
  std::string error;
  while (!stop_) {
    std::optional<Frame> frame;
    try {
      frame = source_.next();
    } catch (const std::exception& e) {
      end_state = SourceState::Failed;
      error = e.what();
      break;
    }
    if (!frame) {
      end_state = stop_ ? SourceState::Stopped : SourceState::Ended;
      break;
    }
    if (realtime_) {  // pace at the stamps, in short sleeps so that stop() is noticed
      if (!first_stamp_s) first_stamp_s = frame->stamp_s, t0 = Clock::now();
      const auto due = t0 + std::chrono::duration_cast<Clock::duration>(
                                std::chrono::duration<double>(frame->stamp_s - *first_stamp_s));
      while (!stop_ && Clock::now() < due)
        std::this_thread::sleep_until(std::min(due, Clock::now() + std::chrono::milliseconds(20)));
    }
    const auto arrival = Clock::now();
    received_.fetch_add(1);
    received_rate_.add(arrival);
    {
      std::lock_guard lock(mutex_);
      data_s_ = source_.data_seconds();
    }
    // Latency counts from when the data reached the host (before decoding and pose matching)
    // where the source knows it.
    const auto received = frame->received_at.value_or(arrival);
    queue_.push({std::move(*frame), received}, live_ != nullptr || realtime_);
  }
  {
    std::lock_guard lock(mutex_);
    source_state_ = end_state;
    source_error_ = error;
  }
  queue_.close();
}

void LiveMapper::request_flush() {
  QueuedFrame marker;
  marker.arrival = Clock::now();
  marker.flush = true;
  queue_.push(std::move(marker), true);
}

void LiveMapper::map_loop() {
  while (std::optional<QueuedFrame> item = queue_.pop()) {
    if (item->flush) {
      map_.write([&](RadarMap&) { pipeline_.finish(); });
      const PipelineStats s = pipeline_.stats();
      std::lock_guard lock(mutex_);
      stats_ = s;
      continue;
    }
    try {
      map_.write([&](RadarMap&) { pipeline_.process(item->frame); });
    } catch (const std::exception& e) {  // a frame the pipeline refuses (e.g. another bin count)
      std::lock_guard lock(mutex_);
      ++mapping_errors_;
      mapping_error_ = "frame at " + std::to_string(item->frame.stamp_s) + " s: " + e.what();
      continue;
    }
    const auto now = Clock::now();
    latency_.add(std::chrono::duration<double>(now - item->arrival).count());
    processed_.fetch_add(1);
    processed_rate_.add(now);
    {
      std::lock_guard path_lock(path_mutex_);
      path_.add(item->frame.stamp_s, item->frame.T_world_base);
    }
    const PipelineStats s = pipeline_.stats();
    std::lock_guard lock(mutex_);
    stats_ = s;
    last_stamp_s_ = item->frame.stamp_s;
  }
  map_.write([&](RadarMap&) { pipeline_.finish(); });
  const PipelineStats s = pipeline_.stats();
  {
    std::lock_guard lock(mutex_);
    stats_ = s;
    mapping_done_ = true;
  }
  done_cv_.notify_all();
}

bool LiveMapper::wait_done(double timeout_s) const {
  std::unique_lock lock(mutex_);
  return done_cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return mapping_done_; });
}

void LiveMapper::clear_path() {
  std::lock_guard lock(path_mutex_);
  path_.clear();
}

PosePath LiveMapper::path() const {
  std::lock_guard lock(path_mutex_);
  return path_;
}

PipelineStats LiveMapper::pipeline_stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

MapperStatus LiveMapper::status() const {
  const auto now = Clock::now();
  MapperStatus s;
  {
    std::lock_guard lock(mutex_);
    s.source_state = source_state_;
    s.source_error = source_error_;
    s.mapping_done = mapping_done_;
    s.pipeline = stats_;
    s.data_s = data_s_;
    s.last_stamp_s = last_stamp_s_;
    s.mapping_errors = mapping_errors_;
    s.mapping_error = mapping_error_;
  }
  s.received = received_.load();
  s.processed = processed_.load();
  s.dropped = queue_.dropped();
  s.queue_depth = queue_.depth();
  s.queue_capacity = queue_.capacity();
  s.queue_high_water = queue_.high_water();
  s.received_per_s = received_rate_.per_second(now);
  s.processed_per_s = processed_rate_.per_second(now);
  s.latency = latency_.summary();
  s.uptime_s = std::chrono::duration<double>(now - created_).count();
  if (live_) s.link = live_->link_status();
  return s;
}

}  // namespace omni
