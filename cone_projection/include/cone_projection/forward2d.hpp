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
};

// A known side gives project_planar's point with weight 1. An unknown side gives nothing
// (AmbiguousSide) with UnknownSide::Skip; with UnknownSide::Split the two mirror points share
// the weight: 0.5 each when both lie in the azimuth field of view, 1 for the only one that does
// (the FOV resolves the side), a single point when they coincide (alpha = 0 or 180 deg).
Forward2dResult project_forward2d(const Detection& detection, PathSide side, const ProjectionOptions& options);

}  // namespace omni
