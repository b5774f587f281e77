#include "cone_projection/option_keys.hpp"

#include <optional>
#include <string>

#include "radar_io/core/option_key_builders.hpp"
#include "radar_io/core/option_rules.hpp"

namespace omni {

const OptionKeys<ProjectionOptions>& projection_option_keys() {
  static const OptionKeys<ProjectionOptions> table = {
      keys::choice<ProjectionOptions, GeometryMode>(
          "mode", OMNI_KEY_FIELD(mode), {kGeometryModes.begin(), kGeometryModes.end()}, "reprojection geometry"),
      keys::number<ProjectionOptions>("fov_azimuth_deg", OMNI_KEY_FIELD(fov_azimuth_deg), key_range::left_open(0, 180),
                                      "half-angle of the azimuth field of view (deg)"),
      keys::number<ProjectionOptions>("fov_elevation_deg", OMNI_KEY_FIELD(fov_elevation_deg),
                                      key_range::left_open(0, 90), "half-angle of the elevation field of view (deg)"),
      keys::choice<ProjectionOptions, UnknownSide>("unknown_side", OMNI_KEY_FIELD(unknown_side),
                                                   {{"split", UnknownSide::Split}, {"skip", UnknownSide::Skip}},
                                                   "forward2d: a detection (side_decision detection) or a track "
                                                   "(side_decision track) whose side the DOA cannot tell"),
      keys::number<ProjectionOptions>(
          "side_min_separation_deg", OMNI_KEY_FIELD(side_min_separation_deg), key_range::closed(0, 90),
          "forward2d, side_decision detection: DOA margin between the mirror candidates (deg)"),
      keys::choice<ProjectionOptions, SideDecision>(
          "side_decision", OMNI_KEY_FIELD(side_decision),
          {{"track", SideDecision::Track}, {"detection", SideDecision::Detection}},
          "forward2d: the side is decided per track from its accumulated DOA (its detections wait), or per detection"),
      keys::number<ProjectionOptions>(
          "side_decision_llr", OMNI_KEY_FIELD(side_decision_llr), key_range::closed(0.1, 1000),
          "forward2d, side_decision track: log-likelihood ratio of left over right that decides a track"),
      keys::number<ProjectionOptions>("undecided_split_max_offset_m", OMNI_KEY_FIELD(undecided_split_max_offset_m),
                                      key_range::closed(0, 10),
                                      "forward2d, side_decision track, unknown_side split: a track that never decided "
                                      "is split only within this of the path line, skipped farther out (m)"),
      keys::number<ProjectionOptions>(
          "side_doa_sigma_deg", OMNI_KEY_FIELD(side_doa_sigma_deg), key_range::closed(0, 45),
          "forward2d, side_decision track: bearing error added to the DOA's phase noise (deg)"),
      keys::number<ProjectionOptions>("ring_elevation_sigma_deg", OMNI_KEY_FIELD(ring_elevation_sigma_deg),
                                      key_range::closed(0, 90),
                                      "ring3d: a detection's evidence along its arc falls off as a Gaussian in "
                                      "elevation about the beam plane with this sigma (deg; 0 = by arc length only)"),
      keys::number<ProjectionOptions>("spread_max_arc_m", OMNI_KEY_FIELD(spread_max_arc_m), key_range::closed(0, 10),
                                      "forward2d: a detection over max_cross_range_sigma_m is spread over its possible "
                                      "arc when that is at most this long (m; 0 = rejected)"),
      keys::flag<ProjectionOptions>("track_fusion", OMNI_KEY_FIELD(track_fusion),
                                    "place a track's detections by the fit of one round reflector to the track's "
                                    "ranges when it beats their own angles (ring3d: their cone angles)"),
      keys::integer<ProjectionOptions>("track_fusion_min_detections", OMNI_KEY_FIELD(track_fusion_min_detections), 4,
                                       1000, "track fusion: detections of a track before its first fit"),
      keys::number<ProjectionOptions>("track_fusion_release_sigma_m", OMNI_KEY_FIELD(track_fusion_release_sigma_m),
                                      key_range::closed(0, 1),
                                      "track fusion: a waiting detection is mapped once its track's fit places it "
                                      "within this cross-range standard error (m)"),
      keys::integer<ProjectionOptions>("track_fusion_max_wait", OMNI_KEY_FIELD(track_fusion_max_wait), 0, 100000,
                                       "track fusion: ... or once this many more detections of its track arrived"),
      keys::number<ProjectionOptions>("track_fusion_max_radius_m", OMNI_KEY_FIELD(track_fusion_max_radius_m),
                                      key_range::closed(0, 100),
                                      "track fusion: largest reflector radius a fit may use (m)"),
      keys::number<ProjectionOptions>("track_fusion_max_rms_m", OMNI_KEY_FIELD(track_fusion_max_rms_m),
                                      key_range::left_open(0, 1),
                                      "track fusion: largest RMS range residual of an accepted fit (m)"),
      keys::flag<ProjectionOptions>("track_fusion_walls", OMNI_KEY_FIELD(track_fusion_walls),
                                    "track fusion (side2d, forward2d): a track no round reflector explains is "
                                    "fitted as a wall seen at its foot points; its detections share its normal"),
      keys::flag<ProjectionOptions>("pass_alignment", OMNI_KEY_FIELD(pass_alignment),
                                    "two_sensor3d: passes aligned on the reflectors they share (the odometry's "
                                    "drift corrected by re-observed landmarks)"),
      keys::number<ProjectionOptions>("pass_alignment_gate_m", OMNI_KEY_FIELD(pass_alignment_gate_m),
                                      key_range::left_open(0, 1),
                                      "pass alignment: a fit matches a landmark only this close (m)"),
      keys::number<ProjectionOptions>("pass_alignment_max_fit_sigma_m", OMNI_KEY_FIELD(pass_alignment_max_fit_sigma_m),
                                      key_range::left_open(0, 1),
                                      "pass alignment: fits less certain than this (largest axis) are not used (m)"),
      keys::number<ProjectionOptions>(
          "pass_alignment_fit_sigma_floor_m", OMNI_KEY_FIELD(pass_alignment_fit_sigma_floor_m), key_range::closed(0, 1),
          "pass alignment: a fit's place is never taken as better known than this (m): its covariance is blind to "
          "the odometry's drift along the pass"),
      keys::number<ProjectionOptions>("pass_alignment_yaw_noise_deg_per_sqrt_m",
                                      OMNI_KEY_FIELD(pass_alignment_yaw_noise_deg_per_sqrt_m), key_range::closed(0, 10),
                                      "pass alignment: the odometry's heading random walk (deg per sqrt(m), 1 sigma)"),
      keys::number<ProjectionOptions>(
          "max_cross_range_sigma_m", OMNI_KEY_FIELD(max_cross_range_sigma_m), key_range::closed(0, 10),
          "largest cross-range standard error R sigma(v_D/v_R) / sin(alpha) still mapped (m; 0 = off)"),
      keys::number<ProjectionOptions>(
          "doa_tolerance_deg", OMNI_KEY_FIELD(doa_tolerance_deg), key_range::closed(0, 90),
          "ring3d / two_sensor3d: measured DOA +- this narrows the arc or gates candidates (deg)"),
      keys::number<ProjectionOptions>("two_sensor_gap_m", OMNI_KEY_FIELD(two_sensor_gap_m), key_range::left_open(0, 1),
                                      "two_sensor3d: largest gap between the two radars' circles that still meets (m)"),
      keys::flag<ProjectionOptions>("ground_constraint", OMNI_KEY_FIELD(ground_constraint),
                                    "two_sensor3d: drop intersections below geometry.ground_z_m"),
      keys::number<ProjectionOptions>("ground_z_m", OMNI_KEY_FIELD(ground_z_m), key_range::any(),
                                      "two_sensor3d: height of the ground in the world frame (m)"),
      keys::flag<ProjectionOptions>("free_space", OMNI_KEY_FIELD(free_space),
                                    "map range bins without a peak as free space on their arc (2D) or shell (3D)"),
      keys::choice<ProjectionOptions, FreeSpaceExtent>(
          "free_space_extent", OMNI_KEY_FIELD(free_space_extent),
          {{"first_peak", FreeSpaceExtent::FirstPeak}, {"all_bins", FreeSpaceExtent::AllBins}},
          "free space: bins nearer than the first echo (first_peak) or every empty bin (all_bins)"),
      keys::number<ProjectionOptions>("free_space_fov_scale", OMNI_KEY_FIELD(free_space_fov_scale),
                                      key_range::left_open(0, 1),
                                      "free space only inside this fraction of the FOV half-angles"),
      keys::number<ProjectionOptions>("free_space_weight", OMNI_KEY_FIELD(free_space_weight),
                                      key_range::left_open(0, 1),
                                      "weight of one free-space miss update of a voxel per line"),
      keys::number<ProjectionOptions>("free_space_peak_margin_m", OMNI_KEY_FIELD(free_space_peak_margin_m),
                                      key_range::closed(0, 1), "bins within a peak's FWHM / 2 + this are not free (m)"),
      keys::number<ProjectionOptions>("free_space_arc_step_voxels", OMNI_KEY_FIELD(free_space_arc_step_voxels),
                                      key_range::closed(0.05, 10),
                                      "2D free space: sample spacing along the arc (voxels)"),
      keys::number<ProjectionOptions>("free_space_shell_step_voxels", OMNI_KEY_FIELD(free_space_shell_step_voxels),
                                      key_range::closed(0.05, 20),
                                      "3D free space: sample spacing on the shell (voxels)"),
      keys::integer<ProjectionOptions>("free_space_every_lines", OMNI_KEY_FIELD(free_space_every_lines), 1, 100,
                                       "free space from every n-th line, weighing n lines (1: every line)"),
      keys::flag<ProjectionOptions>(
          "free_space_solid", OMNI_KEY_FIELD(free_space_solid),
          "3D free space: every voxel of the free region, by whole blocks, not shell samples"),
      keys::integer<ProjectionOptions>(
          "free_space_boundary_voxels", OMNI_KEY_FIELD(free_space_boundary_voxels), 1, 8,
          "3D solid free space: blocks this wide (1, 2, 4 or 8 voxels) only partly free are left out"),
  };
  return table;
}

const OptionRules<ProjectionOptions>& projection_option_rules() {
  static const OptionRules<ProjectionOptions> rules = {
      {{"free_space_boundary_voxels"},
       [](const std::string& prefix) { return prefix + "free_space_boundary_voxels is 1, 2, 4 or 8"; },
       [](const ProjectionOptions& o, const std::string& prefix) -> std::optional<std::string> {
         const int b = o.free_space_boundary_voxels;
         if (b == 1 || b == 2 || b == 4 || b == 8) return std::nullopt;
         return prefix + "free_space_boundary_voxels must be 1, 2, 4 or 8";
       }},
  };
  return rules;
}

void validate(const ProjectionOptions& options) {
  keys::check_options(options, projection_option_keys(), projection_option_rules(), "geometry.");
}

}  // namespace omni
