#pragma once
// Everything one run of octo_server is configured with: the option structs of every stage,
// filled by the configuration loader (octo_server/config/loader.hpp) from YAML plus --set overrides.

#include <string>
#include <vector>

#include "cone_projection/options.hpp"
#include "doppler/options.hpp"
#include "octo_server/live/http_options.hpp"
#include "octo_server/live/options.hpp"
#include "octo_server/map/options.hpp"
#include "octo_server/pipeline/pipeline.hpp"
#include "octo_server/ros/options.hpp"
#include "octo_server/run/offline_options.hpp"
#include "radar_io/bag/options.hpp"
#include "radar_io/core/mount.hpp"
#include "radar_io/core/types.hpp"
#include "radar_io/signal/range_processor.hpp"
#include "radar_io/usb/options.hpp"
#include "sim/options.hpp"

namespace omni {

struct AppConfig {
  RadarParams radar;                    // radar.* (sample_rate_hz, bandwidth_hz, carrier_hz, ...)
  RadarMount mount;                     // radar.mount.*, radar.inverted
  RangeFftOptions range_fft;            // radar.range_fft: range transform of packed echoes (fast | full)
  RadarMount mount2;                    // radar.mount2.*, radar.inverted2: sensor 1, used by two_sensor3d only
  SimOptions sim;                       // sim.*
  DopplerOptions doppler;               // doppler.*
  ProjectionOptions geometry;           // geometry.*
  MapOptions map;                       // map.*
  LiveOptions live;                     // live.*: the live server (--http)
  OfflineOptions offline;               // offline.*: offline runs (threads)
  HttpOptions http;                     // http.*: its HTTP API: token, CORS, timeouts, connections
  BagOptions bag;                       // bag.*: topic and frame names of ROS bags (bag: sources, --record)
  RosOptions ros;                       // ros.*: the ROS node (--source ros; topics and frames from bag.*)
  UsbKitOptions usb;                    // radar.usb.*: the RIC60A kit (usb[:SERIAL] sources; serial from the URI)
  std::string source_uri;               // source.uri, e.g. "sim:scenes/side_cans.yaml" (relative to the config file)
  std::string poses_uri;                // source.poses (--poses): pose input of a pose-less radar (usb)
  std::string out_prefix = "maps/out";  // output.prefix
  double progress_interval_s = 1.0;     // output.progress_interval_s: progress line period
};

// The configured belief of every radar on the body, in Frame::sensor_index order: radar.mount,
// then radar.mount2 when geometry.mode is two_sensor3d.
inline std::vector<RadarMount> configured_mounts(const AppConfig& config) {
  if (config.geometry.mode == GeometryMode::TwoSensor3d) return {config.mount, config.mount2};
  return {config.mount};
}

// The options the mapping pipeline takes from the configuration.
inline PipelineOptions pipeline_options(const AppConfig& config) {
  return {config.radar, configured_mounts(config), config.doppler, config.geometry, config.map};
}

}  // namespace omni
