#pragma once
// Where two 3D circles meet or come closest (thesis 3.5: two sensors' reprojection circles).

#include <vector>

#include "cone_projection/circle3.hpp"

namespace omni {

// A local closest approach of two circles: the nearest point pair and its distance.
struct CircleApproach {
  Vec3 on_a = Vec3::Zero();
  Vec3 on_b = Vec3::Zero();
  double gap_m = 0.0;
};

// The local closest approaches of circles a and b, smallest gap first (at most a handful; two
// intersection points give two approaches of gap 0). Numeric: the squared distance from
// a(phi) to b is closed form (point_circle_distance); it is sampled at 720 angles of a and
// every sampled local minimum is refined by Brent's method (Boost.Math) on its bracket.
// Works for any pair, including parallel planes, a zero radius and coplanar circles; the
// global minimum is exact up to ~1e-8 rad of phi unless two minima lie within one sample.
std::vector<CircleApproach> closest_approaches(const Circle3& a, const Circle3& b);

// Candidate common points of two circles and how close they come.
struct CircleMeeting {
  double gap_m = 0.0;              // smallest distance between the circles
  std::vector<Vec3> points_world;  // 0, 1 or 2 candidates (empty when gap_m > tolerance)
};

// Candidate common points when the circles come within gap_tolerance_m.
// Parallel normals (within 1e-4 rad; a rigid body that translates): closed form. The circles
// are moved along the normal to their mid-plane and intersected there: 2 points mirrored about
// the plane through both centres and the normal, 1 point when they touch or miss by at most the
// tolerance (midpoint of the nearest points), none otherwise; the gap combines the along-track
// offset and the in-plane miss. Coaxial circles give no points (every or no point is common).
// Otherwise: midpoints of the closest approaches (closest_approaches) within the tolerance.
CircleMeeting meet_circles(const Circle3& a, const Circle3& b, double gap_tolerance_m);

// True when the normals are parallel or antiparallel within 1e-4 rad.
bool parallel_circles(const Circle3& a, const Circle3& b);

}  // namespace omni
