#pragma once
// Planar detections fused per track (side2d, forward2d on a decided side). A static reflector
// that a radar tracks while it moves is one place: its ranges r_k from the radar positions x_k
// trilaterate it (the synthetic aperture of the track), r_k = |c - x_k| - a, with c the centre
// of a round reflector of radius a (a can, a leg, a pole; a = 0 for a point). One detection's
// Doppler angle places it with the cross-range error R s / sin(alpha); the track's fit places
// every detection of the track at its measured range on the bearing towards c, with the error
// of the fit, which shrinks as the track grows and its angles spread (issue 17 item 3: later
// lines at larger angles sharpen the early, near-axis ones). A track whose ranges no round
// reflector explains (a wall: its specular point slides along it) is fitted as a plane: seen
// from anywhere, a wall echoes from the foot of the perpendicular, so every detection of the
// track lies along the wall's one normal, r_k = offset - n . x_k. On a straight pass that is the
// track's whole range-over-travel slope instead of each short window's, and the radar's
// positions (the odometry integrated) enter instead of its speed. Only when neither explains
// the ranges does a track keep its own angles.

#include <map>
#include <optional>
#include <vector>

#include "cone_projection/options.hpp"
#include "cone_projection/sample_split.hpp"
#include "cone_projection/side_choice.hpp"
#include "doppler/range_line.hpp"
#include "radar_io/core/types.hpp"

namespace omni {

// The least-squares reflector of one track.
struct TrackPointFit {
  Vec2 centre_xy = Vec2::Zero();                     // world (m)
  double radius_m = 0.0;                             // a, in [0, track_fusion_max_radius_m]
  Eigen::Matrix2d cov_xy = Eigen::Matrix2d::Zero();  // of centre_xy (m^2), scaled by the residual RMS
  double rms_m = 0.0;                                // RMS range residual
  int n = 0;                                         // sightings used
  bool radius_failed = false;                        // a point (a = 0) stands in for a failed radius fit
};

// Fits r_k = |c - x_k| - a to the sightings (radar position xy, range) by damped Gauss-Newton
// from `initial_xy`. nullopt when the fit does not converge, needs a radius beyond
// options.track_fusion_max_radius_m, leaves an RMS residual above options.track_fusion_max_rms_m
// or has fewer than 4 sightings. `bearings` (DOA, optional) also weigh the centre's direction
// from their radar positions: they place a reflector near the line of travel, whose distance
// from the path its ranges tell only to second order. Pure.
std::optional<TrackPointFit> fit_track_point(const std::vector<Vec2>& radar_xy, const std::vector<double>& range_m,
                                             const Vec2& initial_xy, const ProjectionOptions& options,
                                             const std::vector<DoaBearing>& bearings = {});

// The least-squares wall of one track: r_k = offset_m - normal_xy . x_k.
struct TrackWallFit {
  Vec2 normal_xy = Vec2::UnitX();  // unit, world: from the radar towards the wall
  double offset_m = 0.0;           // normal_xy . x of the wall's points
  double normal_sigma_rad = 0.0;   // standard error of the normal's direction, scaled by the residual RMS
  double rms_m = 0.0;              // RMS range residual
  int n = 0;                       // sightings used
};

// Fits r_k = offset - n . x_k to the sightings by damped Gauss-Newton in the normal's direction
// from `initial_normal_xy` (a straight pass leaves the normal's mirror image across the path
// equally good: the start picks the side). nullopt with fewer than 4 sightings, without
// convergence, with an RMS residual above options.track_fusion_max_rms_m, or when a range is not
// in front of the wall. Pure.
std::optional<TrackWallFit> fit_track_wall(const std::vector<Vec2>& radar_xy, const std::vector<double>& range_m,
                                           const Vec2& initial_normal_xy, const ProjectionOptions& options);

// A planar detection ready to map: at `p_world` when the track's fit placed it (`fused`), else
// projected on its own (p_world unset: the caller runs the ordinary single-detection projection).
struct FusedDetection {
  Detection detection;
  int side = 0;  // +1 left of the path, -1 right
  std::optional<Vec3> p_world;
  double cross_range_sigma_m = 0.0;  // of p_world (fused) or of the detection's own angle
  bool by_wall = false;              // p_world from the track's wall fit (else its round reflector's)
  // Without p_world: the fit's bearing was better than the own angle but beyond the cross-range
  // gate; spread about it (bearing_spread.hpp) when ProjectionOptions::spread_max_arc_m allows.
  std::vector<WeightedPoint> spread;
};

// The per-track bookkeeping. A detection waits until its track's fit places it within
// track_fusion_release_sigma_m (cross-range), until track_fusion_max_wait more detections of its
// track arrived (bounded delay: then the better of fit and own angle), or until the track ends
// (the fit of all it had). Fits start at track_fusion_min_detections. Pure values, no I/O.
class TrackFusion {
 public:
  // With `bearings`, the detections' DOA bearings (side_choice.hpp, doa_bearing) enter the
  // tracks' round fits too.
  explicit TrackFusion(const ProjectionOptions& options, std::optional<SideEvidenceModel> bearings = std::nullopt)
      : options_(options), bearing_model_(bearings) {}
  // One detection of `detection.track_id` on `side`; returns those ready to map (possibly none,
  // possibly several that waited).
  std::vector<FusedDetection> push(const Detection& detection, int side);
  // The track ended: its waiting detections, placed by the fit of all it had.
  std::vector<FusedDetection> end_track(long track_id);
  // Every waiting detection of every track (end of run); the tracks are forgotten.
  std::vector<FusedDetection> flush();
  long fused() const { return fused_; }      // released detections placed by a track's fit
  long unfused() const { return unfused_; }  // released detections left to their own angle

 private:
  // A sighting's ratio v_D / v_R and what it was measured along (ratio_z).
  struct RatioSighting {
    Vec2 v_dir_xy = Vec2::UnitX();  // unit horizontal direction of travel
    double ratio = 0.0;
    double sigma = 0.0;  // of ratio: its window fit's, the mileage's walk and a floor
    double direction_sigma_rad = 0.0;
  };
  struct Waiting {
    Detection detection;
    std::size_t index = 0;  // its place in the track
  };
  struct Track {
    int side = 0;
    std::vector<Vec2> radar_xy;
    std::vector<double> range_m;
    std::vector<Vec2> own_xy;   // the detections' own points (the first fit's start)
    std::vector<double> own_w;  // their inverse cross-range variances
    std::vector<Waiting> waiting;
    std::optional<TrackPointFit> fit;
    std::optional<TrackWallFit> wall;   // only when no round reflector fits (fit unset)
    std::size_t pushed = 0;             // detections of the track so far (the sightings keep the newest)
    std::vector<Detection> held;        // the latest detections whose ranges the fit does not predict
    long spread = 0;                    // detections spread about the fit's bearing so far
    std::vector<DoaBearing> bearings;   // with a bearing model: the sightings' DOA bearings
    std::vector<RatioSighting> ratios;  // the sightings' ratios v_D / v_R, beside radar_xy
  };
  // Appends a detection's sighting (and own point) to the track and queues it.
  void add(Track& track, const Detection& detection);
  // True when the track's fit does not predict the detection's range or its ratio v_D / v_R (a
  // track that moved on to another reflector where two peaks crossed).
  bool misfit(const Track& track, const Detection& detection) const;
  // The ratio's error in its standard errors against a reflector `towards` (unit, from the radar:
  // a round fit's centre, a wall's normal); nullopt without horizontal travel.
  static std::optional<double> ratio_z(const RatioSighting& r, const Vec2& towards_xy);
  static std::optional<RatioSighting> ratio_sighting(const Detection& d);
  // True unless the RMS of the sightings' ratio_z against `towards(radar_xy)` exceeds the
  // refutation limit.
  template <typename Towards>
  static bool ratios_agree(const Track& track, Towards towards);
  void refit(Track& track);
  FusedDetection place(const Track& track, const Detection& detection) const;
  // The waiting detections that are ready (all of them when `all`).
  std::vector<FusedDetection> release(Track& track, bool all);

  ProjectionOptions options_;
  std::optional<SideEvidenceModel> bearing_model_;
  std::map<long, Track> tracks_;
  long fused_ = 0, unfused_ = 0;
};

// The detection's own planar position (no gates): range_m at alpha = acos(ratio) from the
// horizontal velocity, on `side`. nullopt without horizontal motion.
std::optional<Vec3> own_planar_point(const Detection& detection, int side);

}  // namespace omni
