// octo_server: maps a moving FMCW radar's range profiles into OctoMap (docs/command-line.md).
//   octo_server --config FILE [--source URI] [--out PREFIX] [--set KEY=VALUE ...] [--realtime]
//               [--figures] [--http HOST:PORT] [--resume PREFIX.ot] [--poses URI] [--record OUT.bag]
//               [--ros-publish-raw]
// Exit status: 0 done, 2 bad usage or configuration, 1 failure at run time.

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <csignal>

#include "command.hpp"
#include "octo_server/config/loader.hpp"
#include "octo_server/export/map_resume.hpp"
#include "octo_server/figures/gnuplot.hpp"
#include "octo_server/ros/tf_poses.hpp"
#include "octo_server/run/output_prefix.hpp"
#include "octo_server/run/recording.hpp"
#include "octo_server/run/source_factory.hpp"
#include "program.hpp"

int main(int argc, char** argv) {
  omni::app::start_logging("octo_server");
  CLI::App app{"octo_server: reprojection mapping with an unsteered FMCW radar (OctoMap 3D + 2D slice)"};
  std::string config_file, source_uri, out_prefix, http, resume, poses_uri, record_path;
  std::vector<std::string> overrides;
  bool realtime = false, figures = false, ros_publish_raw = false;
  app.add_option("--config", config_file, "YAML configuration (e.g. config/default.yaml)")->required();
  app.add_option("--source", source_uri,
                 "sim:SCENE.yaml | bag:FILE.bag | tcp:HOST:PORT | usb[:SERIAL] | ros (the ROS node; overrides "
                 "source.uri)");
  app.add_option("--out", out_prefix, "output prefix: PREFIX.bt .ot .pcd _slice.pgm/.yaml _views.bin _report.json");
  omni::app::add_set_option(app, overrides);
  app.add_flag("--realtime", realtime, "pace the source at its own time stamps");
  app.add_flag("--figures", figures,
               "also write PREFIX_energy/_doppler/_doa/_map.png and PREFIX_figdata.cbor (radar_plot redraws "
               "from it); needs gnuplot");
  app.add_option("--http", http,
                 "live mode: serve the map over HTTP on HOST:PORT (or PORT, bound to 127.0.0.1) while mapping; "
                 "SIGINT/SIGTERM save and exit")
      ->type_name("HOST:PORT");
  app.add_option("--resume", resume, "continue the map saved in PREFIX.ot (same map.resolution_m)")
      ->type_name("PREFIX.ot");
  app.add_option("--poses", poses_uri,
                 "pose input of a pose-less radar (usb): tcp:HOST:PORT or udp:HOST:PORT (pose lines), or ros "
                 "(tf: map -> odom -> ros.base_frame, odometry on bag.odom_topic) (overrides source.poses)")
      ->type_name("URI");
  app.add_option("--record", record_path,
                 "also record the run as a ROS bag in the thesis layout (radar echoes, /odom, /tf); needs raw "
                 "radar messages (bag:, usb, tcp: echo packets, sim: with sim.level=raw)")
      ->type_name("OUT.bag");
  app.add_flag("--ros-publish-raw", ros_publish_raw,
               "the kit as a ROS driver: also publish the source's raw radar messages as omniradar/RadarEcho on "
               "bag.radar_topic (node octo_server, master from ROS_MASTER_URI), for rosbag record");
  omni::app::add_version_flag(app, "octo_server");
  app.footer("Configuration keys (YAML path = --set KEY):\n" + omni::config_keys_help() +
             "\nExit status: 0 done, 2 bad usage or configuration, 1 failure at run time.");
  // name:=value arguments are ROS remappings (roslaunch adds __name:= and __log:=): for ros::init.
  std::vector<std::string> ros_args;
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    if (i > 0 && std::string(argv[i]).find(":=") != std::string::npos)
      ros_args.emplace_back(argv[i]);
    else
      args.push_back(argv[i]);
  }
  if (const auto rc = omni::app::parse(app, static_cast<int>(args.size()), args.data())) return *rc;

  // --source, --out and --poses are validated like any other override.
  if (!source_uri.empty()) overrides.push_back("source.uri=" + source_uri);
  if (!out_prefix.empty()) overrides.push_back("output.prefix=" + out_prefix);
  if (!poses_uri.empty()) overrides.push_back("source.poses=" + poses_uri);
  omni::app::Invocation run;
  run.config_file = config_file;
  run.realtime = realtime;
  run.http = http;
  run.ros_args = ros_args;
  try {
    run.config = omni::load_config(config_file, overrides);
  } catch (const omni::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  if (run.config.source_uri.empty()) {
    spdlog::error("no source: give --source URI or source.uri in {}", config_file);
    return 2;
  }
  if (const std::string err = omni::check_output_prefix(run.config.out_prefix); !err.empty()) {
    spdlog::error("{}", err);
    return 2;
  }
  if (figures && !http.empty()) {
    spdlog::error("--figures works with offline runs, not with --http");
    return 2;
  }
  if (figures) {
    try {
      run.gnuplot = omni::find_gnuplot();
    } catch (const omni::GnuplotError& e) {
      spdlog::error("--figures: {}", e.what());
      return 2;
    }
  }
  if (run.config.source_uri == "ros") {
    if (figures || !record_path.empty() || ros_publish_raw) {
      spdlog::error(
          "--source ros: --figures, --record and --ros-publish-raw work with the other sources (use rosbag record)");
      return 2;
    }
    try {
      run.map =
          resume.empty() ? std::make_unique<omni::RadarMap>(run.config.map) : omni::load_map_ot(resume, run.config.map);
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      return 2;
    }
    omni::app::stop_on_signals();
    run.stop = &omni::app::stop_flag();
    return omni::app::run_ros_command(run);
  }
  try {
    // --poses ros: the kit's poses from tf (the node octo_server).
    const omni::PoseProviderFactory ros_poses = [&](omni::PoseStream& stream) -> std::unique_ptr<omni::PoseProvider> {
      return std::make_unique<omni::TfPoses>(
          run.config, ros_args, stream, [](const std::string& line) { spdlog::info("{}", line); },
          [](const std::string& line) { spdlog::warn("{}", line); });
    };
    run.source = omni::open_source(
        run.config.source_uri, run.config, [](const std::string& line) { spdlog::info("{}", line); }, ros_poses);
    if (!record_path.empty()) run.record = omni::start_recording(record_path, run.config, *run.source);
    if (ros_publish_raw) omni::app::start_ros_publish_raw(run);
    run.map =
        resume.empty() ? std::make_unique<omni::RadarMap>(run.config.map) : omni::load_map_ot(resume, run.config.map);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }

  omni::app::stop_on_signals();
  omni::ProgressLine progress(stderr, run.config.progress_interval_s);
  run.stop = &omni::app::stop_flag();
  run.progress = &progress;
  return http.empty() ? omni::app::run_offline_command(run) : omni::app::run_live_command(run);
}
