#pragma once
// octo_server's command line as parsed, and its two commands: the offline run and the live server.
// Both log through spdlog (only the programs log) and return the exit status: 0 done, 2 bad usage
// or configuration, 1 failure at run time (what was mapped is still written).

#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "octo_server/config/app_config.hpp"
#include "octo_server/map/radar_map.hpp"
#include "octo_server/run/progress.hpp"
#include "radar_io/bag/writer.hpp"
#include "radar_io/core/record_sink.hpp"
#include "radar_io/core/source.hpp"

namespace omni::app {

// Hands a source's raw data to two sinks (--record's bag and --ros-publish-raw's topic), from the
// source's threads; the bag can be let go before it is closed (a live source keeps acquiring).
class TeeSink : public RecordSink {
 public:
  TeeSink(RecordSink* bag, RecordSink* topic) : bag_(bag), topic_(topic) {}
  void on_echo(const RadarEcho& echo) override {
    std::lock_guard lock(mutex_);
    if (bag_) bag_->on_echo(echo);
    topic_->on_echo(echo);
  }
  void on_odometry(double t, const Iso3& T) override {
    std::lock_guard lock(mutex_);
    if (bag_) bag_->on_odometry(t, T);
  }
  void on_map_odom(double t, const Iso3& T) override {
    std::lock_guard lock(mutex_);
    if (bag_) bag_->on_map_odom(t, T);
  }
  // No more calls reach the bag after this returns.
  void drop_bag() {
    std::lock_guard lock(mutex_);
    bag_ = nullptr;
  }

 private:
  std::mutex mutex_;
  RecordSink* bag_;
  RecordSink* topic_;
};

// What main() parsed and opened, handed to a command.
struct Invocation {
  // --ros-publish-raw (and the tee with --record): declared before the source, so they outlive it.
  std::unique_ptr<RecordSink> ros_raw;
  std::unique_ptr<TeeSink> tee;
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

// --ros-publish-raw: publishes the source's raw radar messages on bag.radar_topic (beside --record's
// bag, if any). Throws SourceError for a source without raw messages.
void start_ros_publish_raw(Invocation& run);

// Closes the --record bag, if any; false (logged) when that fails.
bool close_recording(Invocation& run);

}  // namespace omni::app
