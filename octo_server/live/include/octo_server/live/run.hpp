#pragma once
// The live mode of octo_server (`--http HOST:PORT`): the source and mapping threads, the HTTP
// API, autosaves, and the final save when asked to stop (SIGINT / SIGTERM).

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "octo_server/config/app_config.hpp"
#include "octo_server/map/radar_map.hpp"
#include "octo_server/run/progress.hpp"
#include "radar_io/core/source.hpp"

namespace omni {

struct LiveRunOptions {
  std::string http_host = "127.0.0.1";
  std::uint16_t http_port = 0;              // 0: any free port (the log line names it)
  bool realtime = false;                    // pace a recorded source at its stamps
  const std::atomic<bool>* stop = nullptr;  // set from a signal handler: save and return
  std::string config_file;                  // for the reports
  ProgressLine* progress = nullptr;
  std::function<void(const std::string&)> info, warn;  // log lines (may be empty)
  // Told the generated HTTP token once at start (a line for the operator, not for a log file).
  std::function<void(const std::string&)> announce_token;
};

// Serves and maps until *options.stop, then stops reading, maps what was received, flushes the
// pipeline and saves everything under output.prefix. Returns the exit status: 0, or 1 when the
// final save failed or the source failed. Throws std::runtime_error when the HTTP address
// cannot be bound and std::invalid_argument for a configuration the pipeline rejects (before
// anything runs).
int run_live(const AppConfig& config, Source& source, std::unique_ptr<RadarMap> map, const LiveRunOptions& options);

}  // namespace omni
