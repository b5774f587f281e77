#include "octo_server/run/report.hpp"

#include <sys/resource.h>

namespace omni {

double peak_rss_mib() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

nlohmann::json make_report(const std::string& source, const std::string& config_file, const AppConfig& config,
                           const PipelineStats& stats, const RadarMap& map, const RunTiming& timing,
                           const std::optional<Quality>& quality) {
  const auto& tree = map.tree();
  std::size_t occupied = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
    if (tree.isNodeOccupied(*it)) ++occupied;

  nlohmann::json report;
  report["version"] = OMNI_VERSION;
  report["source"] = source;
  report["config"] = config_file;
  report["geometry_mode"] = std::string(geometry_mode_name(config.geometry.mode));
  report["map"] = {{"resolution_m", config.map.resolution_m},
                   {"leaf_nodes", tree.getNumLeafNodes()},
                   {"occupied_voxels", occupied},
                   {"memory_bytes", tree.memoryUsage()}};
  report["counts"] = {{"frames", stats.frames},
                      {"interfered_sweeps", stats.interfered_sweeps},
                      {"lines", stats.doppler.lines},
                      {"peaks", stats.doppler.peaks},
                      {"matched", stats.doppler.matched},
                      {"rejected_ratio_above_1", stats.doppler.rejected_ratio},
                      {"edge_ratio_clamped", stats.doppler.edge_ratio},
                      {"rejected_fit_rms", stats.doppler.rejected_fit},
                      {"skipped_standing_still", stats.doppler.skipped_still},
                      {"detections", stats.detections},
                      {"mapped", stats.mapped},
                      {"rejected_outside_fov", stats.rejected_fov},
                      {"rejected_ambiguous_side", stats.rejected_side},
                      {"rejected_no_motion", stats.rejected_motion},
                      {"rejected_uncertain", stats.rejected_uncertain},
                      {"spread_uncertain", stats.spread_uncertain},
                      {"track_fused", stats.track_fused},
                      {"track_fused_walls", stats.track_fused_walls},
                      {"pass_alignment_matches", stats.pass_alignment_matches},
                      {"pass_alignment_landmarks", stats.pass_alignment_landmarks},
                      {"rejected_doa_mismatch", stats.rejected_doa},
                      {"voxel_updates", stats.voxel_updates},
                      {"tracks", stats.doppler.tracks},
                      {"dynamic_tracks", stats.doppler.dynamic_tracks},
                      {"suppressed_dynamic", stats.doppler.suppressed_dynamic},
                      {"doa_known", stats.doppler.doa_known},
                      {"side_left", stats.side_left},
                      {"side_right", stats.side_right},
                      {"side_unknown", stats.side_unknown},
                      {"side_tracks_decided", stats.side_tracks_decided},
                      {"side_tracks_undecided", stats.side_tracks_undecided},
                      {"free_space_updates", stats.free_space_updates},
                      {"free_space_out_of_view", stats.free_space_out_of_view},
                      {"two_sensor_pairs", stats.two_sensor_pairs},
                      {"two_sensor_unpaired", stats.two_sensor_unpaired},
                      {"two_sensor_rejected", stats.two_sensor_rejected}};
  if (pass_alignment_applies(config.geometry)) {
    // The odometry's drift that the passes' shared reflectors told, at the end of the run.
    report["pass_alignment"] = {{"yaw_deg", stats.pass_alignment_yaw_deg},
                                {"shift_m", stats.pass_alignment_shift_m},
                                {"matches", stats.pass_alignment_matches},
                                {"landmarks", stats.pass_alignment_landmarks}};
  }
  const double factor = timing.processing_s > 0.0 ? timing.data_s / timing.processing_s : 0.0;
  report["timing"] = {{"data_s", timing.data_s}, {"processing_s", timing.processing_s}, {"realtime_factor", factor}};
  report["memory"] = {{"peak_rss_mib", peak_rss_mib()}};
  if (quality) report["quality"] = quality->to_json();
  return report;
}

}  // namespace omni
