#include "octo_server/run/offline_run.hpp"

#include <chrono>
#include <thread>

#include "octo_server/run/frame_reader.hpp"
#include "octo_server/run/report.hpp"
#include "octo_server/run/source_report.hpp"
#include "radar_io/core/live_source.hpp"

namespace omni {

RunResult run_offline(const AppConfig& config, Source& source, RadarMap& map, const RunControls& controls) {
  using Clock = std::chrono::steady_clock;
  MappingPipeline pipeline(pipeline_options(config), map);
  pipeline.set_observer(controls.observer);
  const auto t_start = Clock::now();
  auto elapsed_s = [&] { return std::chrono::duration<double>(Clock::now() - t_start).count(); };
  std::optional<double> first_stamp_s;
  RunResult result;
  // A live source (tcp:, usb) can block in next() for as long as the link is down: a watcher
  // turns the stop request (SIGINT / SIGTERM) into interrupt(), so the map is still saved.
  std::jthread watcher;
  if (auto* live = dynamic_cast<LiveSource*>(&source); live && controls.stop) {
    watcher = std::jthread([live, stop = controls.stop](std::stop_token done) {
      while (!done.stop_requested()) {
        if (stop->load()) {
          live->interrupt();
          return;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    });
  }

  {
    // Live sources block in next() while their link is down and pace themselves: one thread.
    const bool live = dynamic_cast<LiveSource*>(&source) != nullptr;
    FrameReader reader(source, live ? 1 : config.offline.threads,
                       static_cast<std::size_t>(config.offline.queue_frames));
    while (true) {
      if (controls.stop && controls.stop->load()) {
        result.interrupted = true;
        break;
      }
      std::optional<ReadFrame> item = reader.next();
      if (!item) {
        result.interrupted = controls.stop && controls.stop->load();
        break;
      }
      const Frame& frame = item->frame;
      if (!first_stamp_s) first_stamp_s = frame.stamp_s;
      if (controls.realtime) {
        const auto due = t_start + std::chrono::duration<double>(frame.stamp_s - *first_stamp_s);
        std::this_thread::sleep_until(due);
      }
      pipeline.process(frame);
      result.path.add(frame.stamp_s, frame.T_world_base);
      if (controls.progress)
        controls.progress->update(item->progress, item->data_seconds, elapsed_s(), pipeline.stats().mapped);
    }
  }  // the reading thread has stopped: the source is ours again
  if (watcher.joinable()) {
    watcher.request_stop();
    watcher.join();
  }
  pipeline.finish();
  map.prune();  // saved pruned, as octomap_server saves (lossless)

  result.slice = make_slice(map.tree(), config.map.slice_z_min_m, config.map.slice_z_max_m);
  if (const GroundTruth* truth = source.truth())
    result.quality = evaluate_quality(result.slice, *truth, config.radar.max_range_m, config.geometry.fov_azimuth_deg);
  const RunTiming timing{source.data_seconds(), elapsed_s()};
  if (controls.progress) controls.progress->done(timing.data_s, timing.processing_s, pipeline.stats().mapped);
  result.report =
      make_report(source.describe(), controls.config_file, config, pipeline.stats(), map, timing, result.quality);
  result.report["interrupted"] = result.interrupted;
  add_source_report(source, result.report);
  if (const OccupancyGrid* lidar = source.reference_map()) {
    result.lidar = compare_with_lidar(result.slice, *lidar, config.map);
    result.report["lidar"] = result.lidar->to_json();
  }
  return result;
}

}  // namespace omni
