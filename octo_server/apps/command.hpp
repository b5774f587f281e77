#pragma once
// octo_server's command line as parsed, and its two commands: the offline run and the live server.
// Both log through spdlog (only the programs log) and return the exit status: 0 done, 2 bad usage
// or configuration, 1 failure at run time (what was mapped is still written).

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "octo_server/config/app_config.hpp"
#include "octo_server/map/radar_map.hpp"
#include "octo_server/run/progress.hpp"
#include "radar_io/bag/writer.hpp"
#include "radar_io/core/source.hpp"

namespace omni::app {

// What main() parsed and opened, handed to a command.
struct Invocation {
  std::string config_file;
  AppConfig config;
  bool realtime = false;
  std::string http;               // --http HOST:PORT; empty: offline
  std::filesystem::path gnuplot;  // --figures: the gnuplot found; empty: no figures
  std::unique_ptr<Source> source;
  std::unique_ptr<RadarMap> map;
  std::unique_ptr<BagWriter> record;  // --record; null: none
  std::vector<std::string> ros_args;  // name:=value arguments (ROS remappings, roslaunch's __name:=...)
  std::atomic<bool>* stop = nullptr;  // set by SIGINT / SIGTERM
  ProgressLine* progress = nullptr;
};

// Maps the whole source, then writes every output of the prefix (and the figures).
int run_offline_command(Invocation& run);

// Maps live and serves the map over HTTP until stopped, then saves.
int run_live_command(Invocation& run);

// Runs the ROS node (--source ros) until stopped, then saves.
int run_ros_command(Invocation& run);

// Closes the --record bag, if any; false (logged) when that fails.
bool close_recording(Invocation& run);

}  // namespace omni::app
