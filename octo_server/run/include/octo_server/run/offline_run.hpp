#pragma once
// One offline run: drain a source through the pipeline into the map, then build the slice,
// the quality figures (when the source knows the truth), the comparison with a lidar map (when
// the source has one) and the report (with the source's own counters and warnings).

#include <atomic>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "octo_server/config/app_config.hpp"
#include "octo_server/eval/lidar_compare.hpp"
#include "octo_server/eval/quality.hpp"
#include "octo_server/map/slice.hpp"
#include "octo_server/pipeline/pipeline.hpp"
#include "octo_server/run/progress.hpp"
#include "octo_server/viewer/pose_path.hpp"
#include "radar_io/core/source.hpp"

namespace omni {

struct RunControls {
  bool realtime = false;                    // pace frames at their stamps
  const std::atomic<bool>* stop = nullptr;  // set from a signal handler: stop reading, keep the map
  ProgressLine* progress = nullptr;
  std::string config_file;               // for the report
  PipelineObserver* observer = nullptr;  // sees the pipeline's lines and detections (figures)
};

struct RunResult {
  SliceGrid slice;
  std::optional<Quality> quality;
  std::optional<LidarComparison> lidar;  // when the source has a lidar map (a bag's /map)
  nlohmann::json report;
  PosePath path;  // the base poses of the frames fed to the pipeline (for PREFIX.html)
  bool interrupted = false;
};

// Runs `source` to its end (or until *controls.stop). Exceptions from the source propagate;
// the map keeps everything mapped before them.
RunResult run_offline(const AppConfig& config, Source& source, RadarMap& map, const RunControls& controls);

}  // namespace omni
