#pragma once
// forward2d: the side of the path of one track, from its DOA accumulated over the track (issue 17
// item 2). Each detection's own mirror candidates sit at +-alpha = acos(ratio) from the travel
// direction; near the direction of motion the ratio's noise (it is clamped at 1) makes both
// candidates one and the same bearing, and a detection there tells nothing about the side. The
// track's fit of one round reflector (track_fusion.hpp, fit_track_point) knows the reflector's
// distance from the path line from the curvature of its ranges, so once the track is long enough
// the candidates are the bearings to the fitted reflector and to its mirror image across the path
// line, and the DOA of every detection of the track weighs them. Pure values, no I/O.

#include <optional>
#include <vector>

#include "cone_projection/options.hpp"
#include "cone_projection/sample_split.hpp"
#include "cone_projection/side2d.hpp"
#include "cone_projection/side_choice.hpp"
#include "cone_projection/track_fusion.hpp"
#include "doppler/range_line.hpp"

namespace omni {

class TrackSideVote {
 public:
  TrackSideVote(const ProjectionOptions& options, const SideEvidenceModel& model) : options_(options), model_(model) {}

  // Adds one detection of the track; returns the log-likelihood ratio of left over right of all
  // detections so far (positive: left): with the fitted reflector's bearings once a fit exists
  // (track_fusion_min_detections on; refitted on a schedule that keeps the work per detection
  // bounded), else the sum of each detection's own-candidate evidence.
  double add(const Detection& detection);
  double llr() const { return fit_ ? fit_llr_ : own_llr_; }
  // The track's reflector fit (either mirror image of the reflector; which one is undecided).
  const std::optional<TrackPointFit>& fit() const { return fit_; }
  std::size_t size() const { return detections_.size(); }

 private:
  void refit();

  ProjectionOptions options_;
  SideEvidenceModel model_;
  std::vector<Detection> detections_;  // the newest kMaxSightings of the track
  double own_llr_ = 0.0, fit_llr_ = 0.0;
  std::optional<TrackPointFit> fit_;
  std::size_t next_refit_ = 0;
};

// A detection of a track that ended undecided, placed by the track's fit: at its range on the
// bearings to the fitted reflector and to its mirror image, half a hit each (one point when they
// coincide), when the reflector lies within options.undecided_split_max_offset_m of the radar's
// path line (both then mark the same obstacle on the path) and the fit's cross-range error is
// within options.max_cross_range_sigma_m; beyond it, spread about both bearings (half a hit each,
// bearing_spread.hpp, `spread` set) when options.spread_max_arc_m allows. Empty with `reject` set
// otherwise.
struct UndecidedPlacement {
  std::vector<WeightedPoint> points;
  ProjectionReject reject = ProjectionReject::None;
  bool spread = false;
};
UndecidedPlacement place_undecided(const Detection& detection, const TrackPointFit& fit,
                                   const ProjectionOptions& options);

// The point of the fitted reflector's mirror image across the radar's path line (the line through
// the detection's radar position along its horizontal velocity). nullopt without horizontal motion.
std::optional<Vec2> mirror_across_path(const Detection& detection, const Vec2& p_xy);

}  // namespace omni
