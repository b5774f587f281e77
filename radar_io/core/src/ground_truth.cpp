#include "radar_io/core/ground_truth.hpp"

#include <algorithm>
#include <cmath>

namespace omni {

double distance_to_surface_xy(const TruthObject& object, const Vec2& p) {
  switch (object.kind) {
    case ObjectKind::Cylinder:
    case ObjectKind::Bar:
      return std::max(0.0, (p - object.center_xy).norm() - object.radius_m);
    case ObjectKind::Point:
      return (p - object.center_xy).norm();
    case ObjectKind::Wall: {
      const Vec2 ab = object.b_xy - object.a_xy;
      const double len2 = ab.squaredNorm();
      const double t = len2 > 0.0 ? std::clamp((p - object.a_xy).dot(ab) / len2, 0.0, 1.0) : 0.0;
      return (p - (object.a_xy + t * ab)).norm();
    }
  }
  return 0.0;
}

double distance_to_surface_xyz(const TruthObject& object, const Vec3& p) {
  const double dz_m = std::max({0.0, object.z_min_m - p.z(), p.z() - object.z_max_m});
  return std::hypot(distance_to_surface_xy(object, p.head<2>()), dz_m);
}

}  // namespace omni
