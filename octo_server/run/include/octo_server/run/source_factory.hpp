#pragma once
// Opens a frame source from its URI (docs/command-line.md#sources).

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

#include "octo_server/config/app_config.hpp"
#include "radar_io/core/source.hpp"
#include "radar_io/link/posed_source.hpp"

namespace omni {

// Bad source URI or unreadable/invalid source description: exit status 2.
class SourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Receives the lines a live source reports while it runs (the usb kit: configured with its RIC
// read-back, glitches, lost and reconnected). Called from the source's thread; must not throw.
using SourceLog = std::function<void(const std::string&)>;

// `sim:SCENE.yaml` runs the built-in simulator. `bag:FILE.bag` reads a ROS bag in the thesis
// layout (radar_io/bag/source.hpp; a bag without the radar or odometry topic is a SourceError naming the
// topic and listing the bag's). `usb[:SERIAL]` opens and configures the RIC60A kit (radar_io/usb/source.hpp)
// and takes its poses from source.poses (--poses); a kit that cannot be opened is a SourceError
// saying why (not found, busy, no permission with the udev rule). Unknown schemes throw
// SourceError naming the URI and the schemes this build supports. `ros_poses` opens the pose
// provider of `source.poses: ros` (octo_server: tf, octo_server/ros/tf_poses.hpp); without it that
// is a SourceError.
std::unique_ptr<Source> open_source(const std::string& uri, const AppConfig& config, const SourceLog& log = {},
                                    const PoseProviderFactory& ros_poses = {});

}  // namespace omni
