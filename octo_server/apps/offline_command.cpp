// The offline command: map the whole source, then write the prefix's files, the lidar comparison
// and the run figures. A failure while mapping keeps what was mapped and still writes it (exit 1).

#include <spdlog/spdlog.h>

#include "command.hpp"
#include "octo_server/export/exports.hpp"
#include "octo_server/figures/plots.hpp"
#include "octo_server/figures/recorder.hpp"
#include "octo_server/run/offline_run.hpp"
#include "octo_server/viewer/standalone.hpp"

namespace omni::app {
namespace {

// PREFIX.html (octo_server/viewer/standalone.hpp), after every other file: it embeds the figures.
// Not part of the all-or-nothing save set: a view for people, written atomically on its own, so a
// failure here never withholds the map. Returns the exit status.
int write_viewer_page(const Invocation& run, const RunResult& result, bool with_figures) {
  const std::string& prefix = run.config.out_prefix;
  StandaloneView view;
  view.title = std::filesystem::path(prefix).filename().string();
  view.map = run.map.get();
  view.slice = &result.slice;
  view.path = &result.path;
  view.truth = run.source->truth();
  view.summary = standalone_summary(result.report);
  if (with_figures)
    for (const char* suffix : {"_map.png", "_energy.png", "_doppler.png", "_doa.png"})
      view.figures.push_back(prefix + suffix);
  if (result.lidar) view.figures.push_back(prefix + "_overlay.png");
  try {
    write_standalone_html(view, prefix + ".html");
  } catch (const std::exception& e) {
    spdlog::error("{}.html: {}", prefix, e.what());
    return 1;
  }
  spdlog::info("wrote {}.html (the map in a browser, no server needed)", prefix);
  return 0;
}

// Writes the prefix's files, the lidar comparison, the figures and the viewer page; returns the exit status.
int write_outputs(const Invocation& run, RunResult& result, FigureRecorder* recorder) {
  const AppConfig& config = run.config;
  const RadarMap& map = *run.map;
  int status = 0;
  try {
    export_all(map, result.slice, config.map, config.out_prefix, result.report);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  spdlog::info("wrote {}.bt .ot .pcd _slice.pgm _slice.yaml _views.bin _report.json", config.out_prefix);
  if (result.lidar) {
    try {
      export_lidar_comparison(*result.lidar, result.slice, config.map, config.out_prefix);
      spdlog::info(
          "wrote {}_lidar.pgm _lidar.yaml _overlay.png (radar occupied cells on lidar occupied {}, free {}, "
          "unknown {})",
          config.out_prefix, result.lidar->on_lidar_occupied, result.lidar->on_lidar_free,
          result.lidar->on_lidar_unknown);
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
      status = 1;
    }
  }
  bool figures_written = false;
  if (recorder) {
    try {
      FigureData figure_data = recorder->finish(result.slice, map, run.source->truth());
      // With a lidar map the overlay is drawn again with axes, title and key (replacing the plain
      // palette image export_lidar_comparison wrote).
      if (result.lidar) figure_data.lidar = result.lidar->lidar;
      save_run_figures(figure_data, config.out_prefix, run.gnuplot);
      figures_written = true;
      spdlog::info("wrote {}_figdata.cbor _energy.png _doppler.png _doa.png _map.png{}", config.out_prefix,
                   result.lidar ? " _overlay.png" : "");
    } catch (const std::exception& e) {
      spdlog::error("--figures: {}", e.what());
      status = 1;
    }
  }
  if (write_viewer_page(run, result, figures_written) != 0) status = 1;
  if (result.quality) {
    const auto& q = *result.quality;
    spdlog::info("quality: precision {:.3f} recall {:.3f} f1 {:.3f} chamfer {:.3f} m", q.precision, q.recall, q.f1,
                 q.chamfer_m);
  }
  return status;
}

}  // namespace

bool close_recording(Invocation& run) {
  if (!run.record) return true;
  if (run.tee) run.tee->drop_bag();  // the kit keeps acquiring for --ros-publish-raw
  try {
    run.record->close();
    spdlog::info("recorded {} ({} messages)", run.record->path(), run.record->messages());
    return true;
  } catch (const std::exception& e) {
    spdlog::error("--record: {}", e.what());
    return false;
  }
}

int run_offline_command(Invocation& run) {
  const AppConfig& config = run.config;
  RunControls controls{run.realtime, run.stop, run.progress, run.config_file};
  std::unique_ptr<FigureRecorder> recorder;
  if (!run.gnuplot.empty()) {
    recorder = std::make_unique<FigureRecorder>(config, std::filesystem::path(config.out_prefix).filename().string(),
                                                run.source->describe());
    controls.observer = recorder.get();
  }
  RunResult result;
  int status = 0;
  try {
    result = run_offline(config, *run.source, *run.map, controls);
  } catch (const std::invalid_argument& e) {
    spdlog::error("{}: {}", run.config_file, e.what());
    return 2;
  } catch (const std::exception& e) {
    // Keep what was mapped: export it, then report the failure.
    spdlog::error("{}: {} (exporting what was mapped so far)", run.source->describe(), e.what());
    run.map->prune();
    result.slice = make_slice(run.map->tree(), config.map.slice_z_min_m, config.map.slice_z_max_m);
    result.report = {{"source", run.source->describe()}, {"error", e.what()}};
    status = 1;
  }
  if (result.interrupted) spdlog::warn("interrupted: saving the map built so far");
  for (const std::string& warning : run.source->warnings()) spdlog::warn("{}", warning);
  if (!close_recording(run)) status = 1;
  const int written = write_outputs(run, result, recorder.get());
  return written != 0 ? written : status;
}

}  // namespace omni::app
