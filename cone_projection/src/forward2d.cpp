#include "cone_projection/forward2d.hpp"

namespace omni {

Forward2dResult project_forward2d(const Detection& detection, PathSide side, const ProjectionOptions& options) {
  Forward2dResult result;
  if (side != PathSide::Unknown) {
    const Side2dResult r = project_planar(detection, static_cast<int>(side), options);
    result.reject = r.reject;
    if (r.p_world) result.points.push_back({*r.p_world, 1.0});
    return result;
  }
  if (options.unknown_side == UnknownSide::Skip) {
    result.reject = ProjectionReject::AmbiguousSide;
    return result;
  }
  const Side2dResult left = project_planar(detection, 1, options);
  const Side2dResult right = project_planar(detection, -1, options);
  if (left.reject == ProjectionReject::NoMotion || left.reject == ProjectionReject::Uncertain) {
    result.reject = left.reject;  // both mirror points share range and angle
    return result;
  }
  for (const Side2dResult* r : {&left, &right}) {
    if (!r->p_world) continue;
    const bool same_as_first =
        !result.points.empty() && (result.points.front().p_world - *r->p_world).norm() < 1e-9 * (1.0 + detection.range_m);
    if (!same_as_first) result.points.push_back({*r->p_world, 1.0});
  }
  if (result.points.empty()) {
    result.reject = ProjectionReject::OutsideFov;
    return result;
  }
  for (WeightedPoint& p : result.points) p.weight = 1.0 / static_cast<double>(result.points.size());
  return result;
}

}  // namespace omni
