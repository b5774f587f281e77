// The ROS command (`--source ros`): the node octo_server until SIGINT / SIGTERM / rosnode kill, then
// the final save. A failure at run time exits 1 (as offline), after saving what was mapped.

#include <spdlog/spdlog.h>
#include <csignal>

#include "command.hpp"
#include "octo_server/ros/raw_publisher.hpp"
#include "octo_server/ros/run.hpp"
#include "octo_server/run/source_factory.hpp"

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

void start_ros_publish_raw(Invocation& run) {
  if (!run.source->attach_recorder(nullptr))
    throw SourceError("--ros-publish-raw: the source " + run.source->describe() + " has no raw radar messages");
  auto pub = std::make_unique<ros_io::RawEchoPublisher>(run.ros_args, run.config.bag.radar_topic);
  spdlog::info("ros: {}", pub->describe());
  RecordSink* sink = pub.get();
  if (run.record) {
    run.tee = std::make_unique<TeeSink>(run.record.get(), pub.get());
    sink = run.tee.get();
  }
  run.ros_raw = std::move(pub);
  run.source->attach_recorder(sink);
}

}  // namespace omni::app
