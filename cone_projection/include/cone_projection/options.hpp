#pragma once
// Options of the reprojection geometry.

#include <array>
#include <string_view>
#include <utility>

namespace omni {

enum class GeometryMode { Side2d, Forward2d, Ring3d, TwoSensor3d };

// Every mode with its name in configurations and reports (geometry.mode), written once.
inline constexpr std::array<std::pair<std::string_view, GeometryMode>, 4> kGeometryModes{{
    {"side2d", GeometryMode::Side2d},
    {"forward2d", GeometryMode::Forward2d},
    {"ring3d", GeometryMode::Ring3d},
    {"two_sensor3d", GeometryMode::TwoSensor3d},
}};

// The name of `mode` in kGeometryModes.
constexpr std::string_view geometry_mode_name(GeometryMode mode) {
  for (const auto& [name, m] : kGeometryModes)
    if (m == mode) return name;
  return "?";
}

// forward2d: what to do with a detection (or, with SideDecision::Track, a whole track) whose
// side the DOA cannot tell.
enum class UnknownSide { Split, Skip };

// forward2d: whose DOA decides the side. Track: the DOA evidence of all of a track's detections
// is accumulated (side_log_likelihood_ratio) and the track's detections wait, both mirror
// hypotheses open, until it decides; then all of them go to that side. A track that ends
// undecided is split or skipped (unknown_side). Detection: every detection on its own DOA.
enum class SideDecision { Track, Detection };

// Free space: which empty range bins of a line are free. FirstPeak: only those nearer than the
// line's first peak (nothing can hide in front of the nearest echo; safe with specular walls,
// which echo only at normal incidence and would otherwise be carved away from every other
// view). AllBins: every bin without a peak (the thesis's backward mapping; only for diffuse scenes).
enum class FreeSpaceExtent { FirstPeak, AllBins };

struct ProjectionOptions {
  GeometryMode mode = GeometryMode::Side2d;
  double fov_azimuth_deg = 80.0;    // half-angle of the azimuth field of view about the boresight
  double fov_elevation_deg = 15.0;  // half-angle in elevation (fan beam: narrow)
  // Detections whose angle is too poorly conditioned to place (close to the direction of travel,
  // where alpha = acos(v_D / v_R) is steep) are not mapped: largest cross-range standard error
  // R * sigma(v_D / v_R) / sin(alpha) accepted, in metres (0 = off).
  double max_cross_range_sigma_m = 0.05;
  // forward2d: such a detection is not only rejected but, when the arc its v_D / v_R leaves
  // possible is at most this long (m), spread over that arc (forward2d.hpp); 0 = always rejected.
  double spread_max_arc_m = 0.0;
  // side2d, forward2d (decided side): every detection of a track placed by the track's fit of a
  // round reflector to its ranges (track_fusion.hpp) when that fit places it better than its
  // own Doppler angle does; ring3d (level passes): its cone angle taken from that fit;
  // two_sensor3d: the pairs of tracks fitted (pair_fusion.hpp).
  bool track_fusion = true;
  int track_fusion_min_detections = 8;          // detections of a track before its first fit
  double track_fusion_release_sigma_m = 0.005;  // a waiting detection is mapped once the fit places it this well
  int track_fusion_max_wait = 50;               // ... or after this many more detections of its track
  double track_fusion_max_radius_m = 1.0;       // largest reflector radius a fit may use (larger: a wall)
  double track_fusion_max_rms_m = 0.01;         // largest RMS range residual of an accepted fit (m)
  // side2d, forward2d: a track no round reflector explains is fitted as a wall (a plane seen at
  // its foot points, track_fusion.hpp, fit_track_wall): its detections share the wall's normal.
  bool track_fusion_walls = true;
  // The odometry's translation walk (m per sqrt(m), 1 sigma): the track and pair fits weigh their
  // ranges by it (generalised least squares) and their covariances hold it (track_fusion.hpp,
  // pair_fusion.hpp). Not a key of its own: the pipeline passes doppler.odometry_noise_per_sqrt_m
  // on.
  double track_fusion_walk_per_sqrt_m = 0.0;
  // two_sensor3d: passes aligned on the reflectors they share (pass_alignment.hpp): the track
  // pairs' fits re-observing an earlier pass's landmark correct the odometry's drift since, and
  // everything mapped after (hits, free space) is placed in the corrected frame. The odometry's
  // translation walk is doppler.odometry_noise_per_sqrt_m (the pipeline passes it on).
  bool pass_alignment = true;
  double pass_alignment_gate_m = 0.10;  // a fit matches a landmark only this close (m)
  // The pair fits' covariances hold the odometry's walk along their tracks (generalised least
  // squares, whiten_walk): a fit 3 cm uncertain still helps, and 1 cm stands for the model's
  // own error (a pole's radius, the heading's walk). Against 1 cm and 2 cm before the fits knew
  // the walk: two_sensor3d F1 0.750 -> 0.783 on random layouts 1-20 (docs/quality.md, session 12).
  double pass_alignment_max_fit_sigma_m = 0.03;          // fits less certain than this are not used (m)
  double pass_alignment_fit_sigma_floor_m = 0.01;        // a fit's place is never taken as better known (m)
  double pass_alignment_yaw_noise_deg_per_sqrt_m = 0.2;  // the odometry's heading walk (deg per sqrt(m))

  // ring3d: a detection's unit of evidence is shared along its visible arc by arc length times a
  // Gaussian in the elevation about the sensor's beam plane with this standard deviation (deg;
  // 0 = by arc length alone). Vertical structures (walls, poles, panels) echo from their point
  // at the radar's own height and the fan beam favours that plane: the 2D case of thesis 3.4 is
  // the 3D circle cut by that plane.
  double ring_elevation_sigma_deg = 0.0;

  // DOA: ring3d narrows its arc to a measured azimuth / elevation +- this; two_sensor3d drops an
  // intersection candidate whose predicted angle differs from a measured DOA by more; forward2d
  // drops a detection whose Doppler angle lies further than this from its DOA bearing.
  double doa_tolerance_deg = 10.0;

  // two_sensor3d (two_sensor3d.hpp)
  double two_sensor_gap_m = 0.05;  // association gate and acceptance: largest gap between the circles
  bool ground_constraint = false;  // drop intersection candidates below ground_z_m (- two_sensor_gap_m)
  double ground_z_m = 0.0;

  // Free space, the thesis's backward mapping (free_space.hpp): range bins in the field of view
  // without a peak are miss evidence on their arc (2D) or shell part (3D).
  bool free_space = false;
  double free_space_weight = 0.2;  // weight of the miss update of one voxel per scan
  FreeSpaceExtent free_space_extent = FreeSpaceExtent::FirstPeak;
  // Free space is claimed only inside this fraction of the field of view's half-angles: towards
  // the FOV edge the antenna gain falls and a weak reflector can go undetected.
  double free_space_fov_scale = 1.0;
  double free_space_peak_margin_m = 0.03;     // bins within a peak's FWHM / 2 + this are not free
  double free_space_arc_step_voxels = 0.5;    // 2D stencil sample spacing along the arc (voxels)
  double free_space_shell_step_voxels = 4.0;  // 3D spacing on the shell (voxels; moving scans fill in)
  // Free space from every n-th line that would free space, as the evidence of the n lines since
  // the last: weight n * free_space_weight, a bin occupied in any of them is not free. 1: every line.
  int free_space_every_lines = 1;
  // 3D free space as a solid (FreeShellRegion, RadarMap::add_free_region): every voxel of the
  // free region gets the miss, whole blocks at once where that is exact, instead of the shell
  // samples every free_space_shell_step_voxels. Blocks free_space_boundary_voxels wide (1, 2, 4
  // or 8) that the region covers only partly are left out: its surface at that granularity.
  bool free_space_solid = false;
  int free_space_boundary_voxels = 4;
  // forward2d: unknown side -> both mirror positions with half weight each (Split), or none.
  UnknownSide unknown_side = UnknownSide::Split;
  // forward2d: the DOA bearing must be this much closer (deg) to one mirror candidate.
  double side_min_separation_deg = 5.0;
  SideDecision side_decision = SideDecision::Track;
  // SideDecision::Track: a track decides when its accumulated log-likelihood ratio of left over
  // right reaches +-side_decision_llr (8: odds of about 3000 to 1); one detection contributes at
  // most a quarter of that, so no single fit decides a track alone.
  double side_decision_llr = 8.0;
  // Bearing error added in quadrature to the DOA's phase noise (deg): mount, multipath.
  double side_doa_sigma_deg = 2.0;
  // SideDecision::Track with UnknownSide::Split: a detection of a track that ended undecided is
  // split over its two mirror points only when they lie within this of the radar's path line
  // (half their distance, R sin(alpha)): both then mark the same obstacle on the path. Farther
  // out one of them would be a mirror ghost, and the detection is skipped (AmbiguousSide).
  double undecided_split_max_offset_m = 0.05;
};

}  // namespace omni
