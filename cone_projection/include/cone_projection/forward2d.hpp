#pragma once
// Forward-looking 2D reprojection (thesis 3.3): the detection lies at +alpha or -alpha from the
// radar's horizontal velocity; the side comes from the DOA (side_choice.hpp) or stays unknown.

#include <vector>

#include "cone_projection/options.hpp"
#include "cone_projection/sample_split.hpp"
#include "cone_projection/side2d.hpp"
#include "cone_projection/side_choice.hpp"

namespace omni {

struct Forward2dResult {
  std::vector<WeightedPoint> points;  // weights sum to 1 when mapped
  ProjectionReject reject = ProjectionReject::None;
  bool spread = false;  // the points spread a too uncertain angle over its arc
};

// A known side gives project_planar's point with weight 1. An unknown side gives nothing
// (AmbiguousSide) with UnknownSide::Skip; with UnknownSide::Split the two mirror points share
// the weight: 0.5 each when both lie in the azimuth field of view, 1 for the only one that does
// (the FOV resolves the side), a single point when they coincide (alpha = 0 or 180 deg).
//
// Spreading (options.spread_max_arc_m > 0): a detection whose cross-range error exceeds
// max_cross_range_sigma_m (a reflector near the direction of travel, small alpha, where
// R sigma / sin(alpha) is large) is spread over the arc of range R its v_D / v_R leaves
// possible, alpha within 3 ratio_sigma of the measured ratio in v_D / v_R (clipped to the
// physical [0, 180] deg), with weights exp(-(cos(alpha) - ratio)^2 / (2 ratio_sigma^2)) that sum
// to 1 (one hit) over the points inside the field of view, sampled every 1 cm of arc; on the
// given side, or on both halves with the same split as above. Later lines at larger angles add
// sharp evidence where the arcs meet the reflector. An arc longer than spread_max_arc_m on one
// side is rejected (Uncertain) as without spreading.
Forward2dResult project_forward2d(const Detection& detection, PathSide side, const ProjectionOptions& options);

}  // namespace omni
