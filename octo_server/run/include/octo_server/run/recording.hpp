#pragma once
// octo_server --record OUT.bag: the run's raw radar messages, odometry and map -> odom
// correction written as a ROS 1 bag in the thesis layout (radar_io/bag/writer.hpp) while it is mapped.
//
// Only sources with raw radar messages can be recorded: bags (re-recorded with the odometry
// they were mapped with: repeats and broken messages dropped) and the simulator at
// sim.level=raw. A simulator at sim.level=profile renders range profiles, not the packed
// echoes a bag holds; recording it is refused rather than writing a bag no RIC60A could have
// produced.

#include <memory>
#include <string>

#include "octo_server/config/app_config.hpp"
#include "radar_io/bag/writer.hpp"
#include "radar_io/core/source.hpp"

namespace omni {

// Creates the bag (topics and frames from config.bag) and attaches it to `source`. Throws
// SourceError (exit status 2) naming the source when it has no raw messages to record, and
// BagError when the file cannot be created.
std::unique_ptr<BagWriter> start_recording(const std::string& path, const AppConfig& config, Source& source);

}  // namespace omni
