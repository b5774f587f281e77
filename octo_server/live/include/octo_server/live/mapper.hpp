#pragma once
// The live run's two threads: the source thread reads frames into a bounded FrameQueue, the
// mapping thread feeds them through the MappingPipeline into the LiveMap. The pipeline is the
// offline one, fed the same frames in the same order, so with nothing dropped the live map equals
// the offline map of the same stream.

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "octo_server/config/app_config.hpp"
#include "octo_server/live/map.hpp"
#include "octo_server/live/meters.hpp"
#include "octo_server/live/queue.hpp"
#include "octo_server/pipeline/pipeline.hpp"
#include "octo_server/viewer/pose_path.hpp"
#include "radar_io/core/live_source.hpp"
#include "radar_io/core/source.hpp"

namespace omni {

enum class SourceState { Running, Ended, Failed, Stopped };

// What GET /status shows of the mapper.
struct MapperStatus {
  SourceState source_state = SourceState::Running;
  std::string source_error;   // why the source failed ("" otherwise)
  bool mapping_done = false;  // queue drained and the pipeline flushed (finish())
  long received = 0;          // frames the source delivered
  long processed = 0;         // frames mapped
  double last_stamp_s = 0.0;  // stamp of the latest frame mapped
  long dropped = 0;           // frames dropped from the full queue (oldest first)
  long mapping_errors = 0;    // frames the pipeline refused (skipped)
  std::string mapping_error;  // the latest such refusal
  std::size_t queue_depth = 0, queue_capacity = 0, queue_high_water = 0;
  double received_per_s = 0.0, processed_per_s = 0.0;  // over the last 5 s
  LatencySummary latency;                              // sweep arrival -> map updated
  double uptime_s = 0.0;
  double data_s = 0.0;  // seconds of data covered by the source so far
  PipelineStats pipeline;
  std::optional<LinkStatus> link;  // for live sources
};

const char* to_string(SourceState state);

class LiveMapper {
 public:
  // `source` and `map` are not owned and must outlive the mapper. Live sources (LiveSource)
  // always drop the oldest queued frame when mapping falls behind; other sources (sim:, bag:)
  // wait for room instead unless `realtime` paces them at their stamps like a live radar.
  // Throws std::invalid_argument for a configuration the pipeline rejects.
  LiveMapper(const AppConfig& config, Source& source, LiveMap& map, bool realtime);
  // stop().
  ~LiveMapper();
  LiveMapper(const LiveMapper&) = delete;
  LiveMapper& operator=(const LiveMapper&) = delete;

  // Registers a listener of the pipeline's lines and detections (not owned; called on the mapping
  // thread under the map's write lock). Before start() only.
  void set_observer(PipelineObserver* observer) { pipeline_.set_observer(observer); }
  // Starts both threads (once).
  void start();
  // Stops reading (interrupting a live source), maps what is queued, flushes the pipeline and
  // joins both threads. Idempotent.
  void stop();
  // Flushes the pipeline (its last range line and undecided tracks, as at the end of a stream)
  // once the frames queued before this call are mapped, and keeps mapping: for a live stream that
  // paused (a played bag ended), so the map holds everything received. Frames after it start a
  // new range line. Thread-safe.
  void request_flush();
  // Waits up to timeout_s for the mapping to be done (the source ended and everything it
  // delivered is mapped); returns whether it is.
  bool wait_done(double timeout_s) const;

  MapperStatus status() const;
  PipelineStats pipeline_stats() const;
  const Source& source() const { return source_; }
  // Clears the latency window (after POST /reset, say).
  void clear_latency() { latency_.clear(); }
  // The base poses of the frames mapped so far (thinned and bounded: octo_server/viewer/pose_path.hpp).
  PosePath path() const;
  // Forgets the path (after POST /reset: the map and the path start again). Thread-safe.
  void clear_path();

 private:
  void read_loop();
  void map_loop();

  const AppConfig config_;
  Source& source_;
  LiveSource* live_;  // source_ when it is a live source, else nullptr
  LiveMap& map_;
  const bool realtime_;
  MappingPipeline pipeline_;  // used by the mapping thread only (and under the map's write lock)
  FrameQueue queue_;
  LatencyWindow latency_;
  RateMeter received_rate_, processed_rate_;
  const std::chrono::steady_clock::time_point created_;

  std::atomic<bool> stop_{false};
  std::atomic<long> received_{0}, processed_{0};
  mutable std::mutex mutex_;  // guards the fields below
  mutable std::condition_variable done_cv_;
  SourceState source_state_ = SourceState::Running;
  std::string source_error_;
  bool mapping_done_ = false;
  PipelineStats stats_;  // published copy of pipeline_.stats()
  double data_s_ = 0.0;
  double last_stamp_s_ = 0.0;
  long mapping_errors_ = 0;
  std::string mapping_error_;
  mutable std::mutex path_mutex_;
  PosePath path_;  // guarded by path_mutex_

  std::thread reader_, mapper_;
  bool started_ = false, stopped_ = false;
};

}  // namespace omni
