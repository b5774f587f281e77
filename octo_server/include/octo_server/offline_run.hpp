#pragma once
// One offline run: drain a source through the pipeline into the map, then build the slice,
// the quality figures (when the source knows the truth) and the report.

#include <atomic>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "octo_server/pipeline.hpp"
#include "octo_server/progress.hpp"
#include "octo_server/quality.hpp"
#include "octo_server/slice.hpp"
#include "radar_io/source.hpp"

namespace omni {

struct RunControls {
  bool realtime = false;                     // pace frames at their stamps
  const std::atomic<bool>* stop = nullptr;   // set from a signal handler: stop reading, keep the map
  ProgressLine* progress = nullptr;
  std::string config_file;                   // for the report
};

struct RunResult {
  SliceGrid slice;
  std::optional<Quality> quality;
  nlohmann::json report;
  bool interrupted = false;
};

// Runs `source` to its end (or until *controls.stop). Exceptions from the source propagate;
// the map keeps everything mapped before them.
RunResult run_offline(const AppConfig& config, Source& source, RadarMap& map, const RunControls& controls);

}  // namespace omni
