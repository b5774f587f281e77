#pragma once
// Left or right of the path from the direction of arrival (thesis 3.3, 4.7.1;
// docs/frames-and-signs.md#direction-of-arrival).

#include <optional>

#include "doppler/range_line.hpp"

namespace omni {

enum class PathSide { Unknown = 0, Left = 1, Right = -1 };

// The two mirror candidates at +-alpha from the radar's horizontal velocity are compared with
// the bearing the DOA implies (the boresight turned by theta in the sensor frame, which also
// covers squinted and inverted mounts). The side whose candidate lies closer to that bearing
// wins when the two differ by at least `min_separation_deg` of angle to the bearing; without a
// DOA estimate, or when the candidates are equally close, the side is Unknown.
PathSide choose_side(const Detection& detection, double min_separation_deg);

// Angle (radians) between the mirror candidate on `side` (+-alpha from the horizontal velocity)
// and the bearing the DOA implies, both horizontal. Nullopt without a DOA estimate, for an
// Unknown side or without horizontal motion. A large value means the Doppler angle and the
// DOA disagree: one of them (or the track) is wrong.
std::optional<double> doa_mismatch_rad(const Detection& detection, PathSide side);

// Evidence for the side of the path from one detection's DOA, to decide a whole track
// (SideDecision::Track): the log-likelihood ratio of Left over Right (positive: left) for a
// Gaussian error of the DOA bearing about the true mirror candidate. The bearing's standard
// error comes from the DOA's phase noise: per cross term max(-2 ln coherence, 1 / SNR) (the
// spread the coherence shows, and the thermal floor of the SNR), over the window's
// `window_points` terms, through d theta = phase_to_sine / cos(theta) d phi, with floor_deg
// added in quadrature. Consecutive detections of a track share all but one line of their fit
// windows, so each counts 1 / window_points; the result is clamped to +-max_abs. 0 without a
// DOA, without horizontal motion, or when neither candidate lies within tolerance_deg of the
// DOA bearing (an echo of something else).
struct SideEvidenceModel {
  double phase_to_sine = 0.686;  // lambda / (2 pi d): sin(theta) per radian of phase
  int window_points = 5;         // lines in one fit window
  double floor_deg = 2.0;
  double tolerance_deg = 10.0;
  double max_abs = 2.0;
};
double side_log_likelihood_ratio(const Detection& detection, const SideEvidenceModel& model);

// A detection's DOA as a horizontal bearing in the world from its radar position, with the
// standard error of that bearing (rad) by the model above, widened by sqrt(window_points) since
// consecutive detections of a track share all but one line of their windows (a track's
// bearings together count as its independent ones). nullopt without a DOA estimate.
struct DoaBearing {
  Vec2 radar_xy = Vec2::Zero();
  Vec2 bearing = Vec2::UnitX();  // unit
  double sigma_rad = 0.0;
};
std::optional<DoaBearing> doa_bearing(const Detection& detection, const SideEvidenceModel& model);

// The same evidence with the candidates of a reflector known to lie at reflector_xy or at its
// mirror image across the radar's path line (a track's fit, track_side.hpp): the bearings from
// the detection's radar position to the two points, instead of +-acos(ratio).
double side_log_likelihood_ratio_toward(const Detection& detection, const Vec2& reflector_xy,
                                        const SideEvidenceModel& model);

}  // namespace omni
