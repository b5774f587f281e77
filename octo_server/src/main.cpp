// octo_server: maps a moving FMCW radar's range profiles into OctoMap (radar-contract.md section 8).
//   octo_server --config FILE [--source URI] [--out PREFIX] [--set KEY=VALUE ...] [--realtime]
//               [--figures] [--http HOST:PORT] [--resume PREFIX.ot] [--poses URI] [--record OUT.bag]
// Exit status: 0 done, 2 bad usage or configuration, 1 failure at run time.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <filesystem>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "octo_server/config_loader.hpp"
#include "octo_server/exports.hpp"
#include "octo_server/figure_gnuplot.hpp"
#include "octo_server/figure_plots.hpp"
#include "octo_server/figure_recorder.hpp"
#include "octo_server/live_run.hpp"
#include "octo_server/map_resume.hpp"
#include "octo_server/offline_run.hpp"
#include "octo_server/run_recording.hpp"
#include "octo_server/source_factory.hpp"
#include "radar_io/tcp_socket.hpp"

namespace {

std::atomic<bool> g_stop{false};

void on_signal(int) { g_stop.store(true); }

// Creates the output folder if needed and checks it can be written; returns an error text or "".
std::string check_output_prefix(const std::string& prefix) {
  namespace fs = std::filesystem;
  fs::path dir = fs::path(prefix).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return "output folder '" + dir.string() + "' cannot be created: " + ec.message();
  if (access(dir.c_str(), W_OK) != 0) return "output folder '" + dir.string() + "' is not writable";
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("octo_server"));
  spdlog::set_pattern("octo_server: %^%l%$: %v");

  CLI::App app{"octo_server: reprojection mapping with an unsteered FMCW radar (OctoMap 3D + 2D slice)"};
  std::string config_file, source_uri, out_prefix;
  std::vector<std::string> overrides;
  bool realtime = false;
  app.add_option("--config", config_file, "YAML configuration (e.g. config/default.yaml)")->required();
  app.add_option("--source", source_uri, "sim:SCENE.yaml | bag:FILE.bag | tcp:HOST:PORT (overrides source.uri)");
  app.add_option("--out", out_prefix, "output prefix: PREFIX.bt .ot .pcd _slice.pgm/.yaml _report.json");
  app.add_option("--set", overrides, "override a configuration key: --set radar.mount.yaw_deg=-90")
      ->type_name("KEY=VALUE");
  app.add_flag("--realtime", realtime, "pace the source at its own time stamps");
  bool figures = false;
  app.add_flag("--figures", figures,
               "also write PREFIX_energy/_doppler/_doa/_map.png and PREFIX_figdata.cbor (radar_plot redraws "
               "from it); needs gnuplot");
  std::string http, resume, poses_uri;
  app.add_option("--http", http,
                 "live mode: serve the map over HTTP on HOST:PORT (or PORT, bound to 127.0.0.1) while mapping; "
                 "SIGINT/SIGTERM save and exit")
      ->type_name("HOST:PORT");
  app.add_option("--resume", resume, "continue the map saved in PREFIX.ot (same map.resolution_m)")
      ->type_name("PREFIX.ot");
  app.add_option("--poses", poses_uri, "pose input of a pose-less radar (usb): tcp:HOST:PORT or udp:HOST:PORT "
                                       "(overrides source.poses)")
      ->type_name("URI");
  std::string record_path;
  app.add_option("--record", record_path,
                 "also record the run as a ROS bag in the thesis layout (radar echoes, /odom, /tf); needs raw "
                 "radar messages (bag:, usb, tcp: echo packets, sim: with sim.level=raw)")
      ->type_name("OUT.bag");
  app.set_version_flag("--version", std::string("octo_server ") + OMNI_VERSION);
  app.footer("Configuration keys (YAML path = --set KEY):\n" + omni::config_keys_help() +
             "\nExit status: 0 done, 2 bad usage or configuration, 1 failure at run time.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }

  // --source and --out are validated like any other override.
  if (!source_uri.empty()) overrides.push_back("source.uri=" + source_uri);
  if (!out_prefix.empty()) overrides.push_back("output.prefix=" + out_prefix);
  if (!poses_uri.empty()) overrides.push_back("source.poses=" + poses_uri);
  omni::AppConfig config;
  try {
    config = omni::load_config(config_file, overrides);
  } catch (const omni::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  if (config.source_uri.empty()) {
    spdlog::error("no source: give --source URI or source.uri in {}", config_file);
    return 2;
  }
  if (const std::string err = check_output_prefix(config.out_prefix); !err.empty()) {
    spdlog::error("{}", err);
    return 2;
  }
  std::filesystem::path gnuplot;
  if (figures) {
    try {
      gnuplot = omni::find_gnuplot();
    } catch (const omni::GnuplotError& e) {
      spdlog::error("--figures: {}", e.what());
      return 2;
    }
  }

  std::unique_ptr<omni::Source> source;
  std::unique_ptr<omni::RadarMap> map;
  std::unique_ptr<omni::BagWriter> bag_record;
  try {
    source = omni::open_source(config.source_uri, config, [](const std::string& line) { spdlog::info("{}", line); });
    if (!record_path.empty()) bag_record = omni::start_recording(record_path, config, *source);
    map = resume.empty() ? std::make_unique<omni::RadarMap>(config.map) : omni::load_map_ot(resume, config.map);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  omni::ProgressLine progress(stderr, config.progress_interval_s);
  if (!http.empty()) {
    if (figures) {
      spdlog::error("--figures works with offline runs, not with --http");
      return 2;
    }
    omni::LiveRunOptions live;
    try {
      const omni::net::Endpoint at = omni::net::parse_endpoint(http);
      live.http_host = at.host;
      live.http_port = at.port;
    } catch (const std::invalid_argument& e) {
      spdlog::error("--http {}", e.what());
      return 2;
    }
    live.realtime = realtime;
    live.stop = &g_stop;
    live.config_file = config_file;
    live.progress = &progress;
    live.info = [](const std::string& line) { spdlog::info("{}", line); };
    live.warn = [](const std::string& line) { spdlog::warn("{}", line); };
    std::signal(SIGPIPE, SIG_IGN);
    int live_status = 0;
    try {
      live_status = omni::run_live(config, *source, std::move(map), live);
    } catch (const std::invalid_argument& e) {
      spdlog::error("{}: {}", config_file, e.what());
      return 2;
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      return 2;
    }
    for (const std::string& warning : source->warnings()) spdlog::warn("{}", warning);
    if (bag_record) {  // the source thread, which fed it, has ended
      try {
        bag_record->close();
        spdlog::info("recorded {} ({} messages)", bag_record->path(), bag_record->messages());
      } catch (const std::exception& e) {
        spdlog::error("--record: {}", e.what());
        live_status = 1;
      }
    }
    return live_status;
  }
  omni::RunControls controls{realtime, &g_stop, &progress, config_file};
  std::unique_ptr<omni::FigureRecorder> recorder;
  if (figures) {
    recorder = std::make_unique<omni::FigureRecorder>(
        config, std::filesystem::path(config.out_prefix).filename().string(), source->describe());
    controls.observer = recorder.get();
  }
  omni::RunResult result;
  int status = 0;
  try {
    result = omni::run_offline(config, *source, *map, controls);
  } catch (const std::invalid_argument& e) {
    spdlog::error("{}: {}", config_file, e.what());
    return 2;
  } catch (const std::exception& e) {
    // Keep what was mapped: export it, then report the failure.
    spdlog::error("{}: {} (exporting what was mapped so far)", source->describe(), e.what());
    result.slice = omni::make_slice(map->tree(), config.map.slice_z_min_m, config.map.slice_z_max_m);
    result.report = {{"source", source->describe()}, {"error", e.what()}};
    status = 1;
  }
  if (result.interrupted) spdlog::warn("interrupted: saving the map built so far");
  for (const std::string& warning : source->warnings()) spdlog::warn("{}", warning);
  if (bag_record) {
    try {
      bag_record->close();
      spdlog::info("recorded {} ({} messages)", bag_record->path(), bag_record->messages());
    } catch (const std::exception& e) {
      spdlog::error("--record: {}", e.what());
      status = 1;
    }
  }

  try {
    omni::export_all(*map, result.slice, config.map, config.out_prefix, result.report);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  spdlog::info("wrote {}.bt .ot .pcd _slice.pgm _slice.yaml _report.json", config.out_prefix);
  if (result.lidar) {
    try {
      omni::export_lidar_comparison(*result.lidar, result.slice, config.map, config.out_prefix);
      spdlog::info("wrote {}_lidar.pgm _lidar.yaml _overlay.png (radar occupied cells on lidar occupied {}, free {}, "
                   "unknown {})", config.out_prefix, result.lidar->on_lidar_occupied, result.lidar->on_lidar_free,
                   result.lidar->on_lidar_unknown);
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      status = 1;
    }
  }
  if (recorder) {
    try {
      omni::FigureData figure_data = recorder->finish(result.slice, *map, source->truth());
      // With a lidar map the overlay is drawn again with axes, title and key (replacing the plain
      // palette image export_lidar_comparison wrote).
      if (result.lidar) figure_data.lidar = result.lidar->lidar;
      omni::save_run_figures(figure_data, config.out_prefix, gnuplot);
      spdlog::info("wrote {}_figdata.cbor _energy.png _doppler.png _doa.png _map.png{}", config.out_prefix,
                   result.lidar ? " _overlay.png" : "");
    } catch (const std::exception& e) {
      spdlog::error("--figures: {}", e.what());
      status = 1;
    }
  }
  if (result.quality) {
    const auto& q = *result.quality;
    spdlog::info("quality: precision {:.3f} recall {:.3f} f1 {:.3f} chamfer {:.3f} m", q.precision, q.recall,
                 q.f1, q.chamfer_m);
  }
  return status;
}
