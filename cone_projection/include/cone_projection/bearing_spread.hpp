#pragma once
// A planar detection whose place a track's fit knows only roughly (a reflector near the line of
// travel, seen from afar: its distance from the path is told by the range curve only to second
// order, and the odometry's walk bends that) is spread over its cross-range uncertainty instead
// of being dropped (issue 17 item 3): along its range circle about the fit's bearing, with
// Gaussian weights of the fit's cross-range sigma that sum to one hit. The circles of a track's
// detections, taken from positions along its path, cross at the reflector, where their
// evidence adds up.

#include <vector>

#include "cone_projection/options.hpp"
#include "cone_projection/sample_split.hpp"
#include "doppler/range_line.hpp"

namespace omni {

// Points every 1 cm of arc within 3 sigma_m of the bearing `bearing_xy` (unit, world) from the
// detection's radar position, at its range, inside the azimuth field of view and on `side` of the
// path (+1 left of the travel direction, -1 right; 0: either); weights sum to 1.
// Empty when the 6 sigma arc is longer than options.spread_max_arc_m (or that is 0), when sigma_m
// or the range is not positive, or when no point lies in the field of view.
std::vector<WeightedPoint> spread_about_bearing(const Detection& detection, const Vec2& bearing_xy, double sigma_m,
                                                int side, const ProjectionOptions& options);

// One track's next spread detection (`points`, one hit in all) weighed down to 1 / k, k its count
// of spreads so far (`count`, incremented): a track's spreads all carry its fit's one cross-range
// error, so they confirm the reflector again and again but tell its place once; over N detections
// they add up to ln(N) + 0.58 hits, not N.
void weigh_track_spread(std::vector<WeightedPoint>& points, long& count);

}  // namespace omni
