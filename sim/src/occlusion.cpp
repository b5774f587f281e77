#include "sim/occlusion.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "sim/materials.hpp"

namespace omni {
namespace {

double cross2(const Vec2& a, const Vec2& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Parameter t in (0, 1) along from -> to where the xy segment is inside the object (the middle
// of the chord for discs), or nullopt when it misses.
std::optional<double> crossing_t(const SceneObject& obj, const Vec2& from, const Vec2& to) {
  const Vec2 d = to - from;
  const double a = d.squaredNorm();
  if (a <= 0.0) return std::nullopt;
  if (obj.kind == ObjectKind::Cylinder || obj.kind == ObjectKind::Bar) {
    const Vec2 rel = from - obj.center_xy;
    const double b = d.dot(rel);
    const double c = rel.squaredNorm() - obj.radius_m * obj.radius_m;
    const double disc = b * b - a * c;
    if (disc <= 0.0) return std::nullopt;
    const double lo = std::max((-b - std::sqrt(disc)) / a, 0.0);
    const double hi = std::min((-b + std::sqrt(disc)) / a, 1.0);
    if (lo >= hi) return std::nullopt;
    return 0.5 * (lo + hi);
  }
  if (obj.kind == ObjectKind::Wall) {
    const Vec2 e = obj.b_xy - obj.a_xy;
    const double den = cross2(d, e);
    if (std::abs(den) < 1e-12) return std::nullopt;  // parallel
    const Vec2 w = obj.a_xy - from;
    const double t = cross2(w, e) / den;
    const double u = cross2(w, d) / den;
    if (t <= 1e-9 || t >= 1.0 - 1e-9 || u < 0.0 || u > 1.0) return std::nullopt;
    return t;
  }
  return std::nullopt;  // points do not occlude
}

}  // namespace

double path_transmission(const std::vector<SceneObject>& objects, int skip_index, const Vec3& from_world,
                         const Vec3& to_world) {
  double factor = 1.0;
  for (std::size_t i = 0; i < objects.size() && factor > 0.0; ++i) {
    if (static_cast<int>(i) == skip_index) continue;
    const SceneObject& obj = objects[i];
    const std::optional<double> t = crossing_t(obj, from_world.head<2>(), to_world.head<2>());
    if (!t) continue;
    const double z = from_world.z() + *t * (to_world.z() - from_world.z());
    if (z < obj.z_min_m || z > obj.z_max_m) continue;
    factor *= find_material(obj.material).value_or(Material{}).two_way_transmission;
  }
  return factor;
}

}  // namespace omni
