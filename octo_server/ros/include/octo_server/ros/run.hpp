#pragma once
// `octo_server --source ros`: the ROS node mapping the radar topic live with the offline pipeline
// (LiveMapper), publishing octomap_server's topics and answering its services, optionally serving
// HTTP beside (`--http`), until SIGINT / SIGTERM or `rosnode kill`; then it maps what arrived and
// saves every output under output.prefix.

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "octo_server/config/app_config.hpp"
#include "octo_server/map/radar_map.hpp"

namespace omni {

struct RosRunOptions {
  std::vector<std::string> ros_args;        // name:=value remappings (roslaunch's __name, __log, ...)
  std::string http;                         // --http HOST:PORT; empty: no HTTP server
  const std::atomic<bool>* stop = nullptr;  // set from a signal handler: save and return
  std::string config_file;                  // for the reports
  std::function<void(const std::string&)> info, warn;
};

// Returns the exit status: 0, or 1 when the final save failed. Throws std::invalid_argument for a
// configuration the pipeline rejects and std::runtime_error when --http cannot be bound.
int run_ros(const AppConfig& config, std::unique_ptr<RadarMap> map, const RosRunOptions& options);

}  // namespace omni
