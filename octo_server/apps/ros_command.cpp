// The ROS command (`--source ros`): the node octo_server until SIGINT / SIGTERM / rosnode kill, then
// the final save. A failure at run time exits 1 (as offline), after saving what was mapped.

#include <spdlog/spdlog.h>
#include <csignal>

#include "command.hpp"
#include "octo_server/ros/run.hpp"

namespace omni::app {

int run_ros_command(Invocation& run) {
  RosRunOptions o;
  o.ros_args = run.ros_args;
  o.http = run.http;
  o.stop = run.stop;
  o.config_file = run.config_file;
  o.info = [](const std::string& line) { spdlog::info("{}", line); };
  o.warn = [](const std::string& line) { spdlog::warn("{}", line); };
  std::signal(SIGPIPE, SIG_IGN);
  try {
    return run_ros(run.config, std::move(run.map), o);
  } catch (const std::invalid_argument& e) {
    spdlog::error("{}: {}", run.config_file, e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}

}  // namespace omni::app
