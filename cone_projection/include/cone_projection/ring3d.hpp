#pragma once
// 3D reprojection (thesis 3.4, docs/frames-and-signs.md#circle-geometry): a detection at range R with
// v_D / v_R = cos(alpha) lies on the circle of radius R sin(alpha) centred R cos(alpha) along the
// radar's velocity. Only the arc inside the sensor's angular window is kept; its evidence is
// spread over the voxels the arc crosses.

#include <optional>
#include <vector>

#include "cone_projection/circle3.hpp"
#include "cone_projection/options.hpp"
#include "cone_projection/sensor_window.hpp"
#include "cone_projection/side2d.hpp"
#include "cone_projection/voxel_key.hpp"
#include "doppler/range_line.hpp"

namespace omni {

// Closed interval [begin_rad, end_rad] of a circle's angle, 0 <= begin < end <= 2 pi.
struct AngleInterval {
  double begin_rad = 0.0;
  double end_rad = 0.0;
  double length() const { return end_rad - begin_rad; }
};

// The detection's circle: centre p + R cos(alpha) v, normal v, radius R sin(alpha).
// Throws std::invalid_argument when v_dir_world is (nearly) zero.
Circle3 ring_circle(const Detection& detection);

// The radar pose of a detection as an isometry (radar frame -> world).
Iso3 detection_pose(const Detection& detection);

// The angle intervals of `circle` whose points the sensor at T_world_radar sees inside
// `window`, sorted and disjoint (an arc through phi = 0 comes as two intervals). Exact: every
// window boundary is the zero set of a trig polynomial of degree <= 2 in phi (azimuth limits:
// planes through the sensor; elevation limits: cones about its z axis); the pieces between
// those zeros are classified by their midpoints. A circle of radius 0 is kept whole or not at
// all according to its centre.
std::vector<AngleInterval> clip_arc(const Circle3& circle, const Iso3& T_world_radar, const SensorWindow& window);

// clip_arc with the field of view: half-angles in degrees about the boresight.
std::vector<AngleInterval> clip_arc_to_fov(const Circle3& circle, const Iso3& T_world_radar, double fov_azimuth_deg,
                                           double fov_elevation_deg);

// The distinct voxels the arcs cross, sorted by key, each with the share of the arc length
// inside it (the weights sum to 1). Exact traversal: the crossings of the circle with every
// voxel boundary plane are computed in closed form. Empty when the intervals have no length.
// A circle of radius 0 gives its centre's voxel with weight 1 (when an interval is given).
// Throws std::invalid_argument unless resolution_m > 0.
std::vector<WeightedVoxel> arc_voxels(const Circle3& circle, const std::vector<AngleInterval>& intervals,
                                      double resolution_m);

struct Ring3dResult {
  std::vector<WeightedVoxel> voxels;                 // weights sum to 1 when mapped
  double arc_length_m = 0.0;                         // length of the visible (clipped) arc
  ProjectionReject reject = ProjectionReject::None;  // OutsideFov when no part of the arc is visible
};

// Reweights arc voxels (weights summing to 1) by exp(-el^2 / (2 sigma^2)), el the elevation of
// each voxel's centre in the sensor frame at T_world_radar, and renormalizes them to sum 1.
// Leaves them as they are when sigma_rad <= 0 or every factor underflows.
void weight_by_elevation(std::vector<WeightedVoxel>& voxels, const Iso3& T_world_radar, double sigma_rad,
                         double resolution_m);

// One ring3d detection: ring_circle, clipped to options' field of view narrowed by the optional
// DOA angles (sensor frame, radians; +- options.doa_tolerance_deg), then arc_voxels, weighted
// by elevation when options.ring_elevation_sigma_deg > 0 (weight_by_elevation).
Ring3dResult project_ring3d(const Detection& detection, const ProjectionOptions& options, double resolution_m,
                            std::optional<double> azimuth_doa_rad = std::nullopt,
                            std::optional<double> elevation_doa_rad = std::nullopt);

}  // namespace omni
