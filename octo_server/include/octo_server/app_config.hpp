#pragma once
// Everything one run of octo_server is configured with: the option structs of every stage,
// filled by the configuration loader (config_loader.hpp) from YAML plus --set overrides.

#include <string>

#include "cone_projection/options.hpp"
#include "doppler/options.hpp"
#include "octo_server/map_options.hpp"
#include "radar_io/mount.hpp"
#include "radar_io/sim_options.hpp"
#include "radar_io/types.hpp"

namespace omni {

struct AppConfig {
  RadarParams radar;            // radar.* (sample_rate_hz, bandwidth_hz, carrier_hz, ...)
  RadarMount mount;             // radar.mount.*, radar.inverted
  SimOptions sim;               // sim.*
  DopplerOptions doppler;       // doppler.*
  ProjectionOptions geometry;   // geometry.*
  MapOptions map;               // map.*
  std::string source_uri;       // source.uri, e.g. "sim:scenes/side_cans.yaml" (relative to the config file)
  std::string out_prefix = "maps/out";  // output.prefix
  double progress_interval_s = 1.0;     // output.progress_interval_s: progress line period
};

}  // namespace omni
