#pragma once
// A circle in 3D, parameterised by an angle phi in [0, 2 pi):
// point(phi) = centre + radius (cos(phi) e1 + sin(phi) e2), with (e1, e2, normal) right-handed.

#include <utility>

#include "radar_io/core/types.hpp"

namespace omni {

struct Circle3 {
  Vec3 centre = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();  // unit
  double radius = 0.0;          // >= 0
};

// A deterministic orthonormal pair (e1, e2) perpendicular to the unit vector n, e1 x e2 = n.
std::pair<Vec3, Vec3> circle_basis(const Vec3& n);

// The point of `circle` at angle phi.
Vec3 circle_point(const Circle3& circle, double phi);

// Distance from q to the nearest point of `circle` (closed form: the nearest point lies in the
// half-plane through the axis and q).
double point_circle_distance(const Vec3& q, const Circle3& circle);

// The nearest point of `circle` to q; for q on the circle's axis every point is nearest and the
// point at phi = 0 is returned.
Vec3 nearest_point_on_circle(const Vec3& q, const Circle3& circle);

}  // namespace omni
