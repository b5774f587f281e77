#include "cone_projection/circle3.hpp"

#include <cmath>

namespace omni {

std::pair<Vec3, Vec3> circle_basis(const Vec3& n) {
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = (a - a.dot(n) * n).normalized();
  return {e1, n.cross(e1)};
}

Vec3 circle_point(const Circle3& circle, double phi) {
  const auto [e1, e2] = circle_basis(circle.normal);
  return circle.centre + circle.radius * (std::cos(phi) * e1 + std::sin(phi) * e2);
}

double point_circle_distance(const Vec3& q, const Circle3& circle) {
  const Vec3 w = q - circle.centre;
  const double z = w.dot(circle.normal);
  const double rho = (w - z * circle.normal).norm();
  return std::hypot(z, rho - circle.radius);
}

Vec3 nearest_point_on_circle(const Vec3& q, const Circle3& circle) {
  const Vec3 w = q - circle.centre;
  const Vec3 in_plane = w - w.dot(circle.normal) * circle.normal;
  const double rho = in_plane.norm();
  if (rho < 1e-12) return circle_point(circle, 0.0);
  return circle.centre + circle.radius * (in_plane / rho);
}

}  // namespace omni
