#include "sim/echo_model.hpp"

#include <algorithm>
#include <cmath>

#include "sim/materials.hpp"
#include "sim/occlusion.hpp"

namespace omni {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The point an object reflects from and its strength before range loss and beam gain.
struct Reflection {
  Vec3 p_world = Vec3::Zero();
  double strength = 0.0;  // volts at 1 m per unit echo_scale_v
  int range_power = 2;    // amplitude falls as 1 / R^range_power
};

std::optional<Reflection> reflection_of(const SceneObject& obj, const Vec3& o_world) {
  const Vec2 o_xy = o_world.head<2>();
  const double z = std::clamp(o_world.z(), obj.z_min_m, obj.z_max_m);
  const double reflectivity = find_material(obj.material).value_or(Material{}).reflectivity;
  switch (obj.kind) {
    case ObjectKind::Cylinder:
    case ObjectKind::Bar: {
      const Vec2 to_center = obj.center_xy - o_xy;
      const double dist_m = to_center.norm();
      if (dist_m <= obj.radius_m) return std::nullopt;  // inside
      const Vec2 s_xy = obj.center_xy - obj.radius_m * to_center / dist_m;
      return Reflection{Vec3(s_xy.x(), s_xy.y(), z), kCylinderEchoScale * std::sqrt(obj.radius_m) * reflectivity, 2};
    }
    case ObjectKind::Wall: {
      const Vec2 ab = obj.b_xy - obj.a_xy;
      const double t = (o_xy - obj.a_xy).dot(ab) / ab.squaredNorm();
      if (t < 0.0 || t > 1.0) return std::nullopt;  // no specular point on the segment
      const Vec2 foot = obj.a_xy + t * ab;
      if ((foot - o_xy).norm() < 1e-9) return std::nullopt;  // radar on the wall
      return Reflection{Vec3(foot.x(), foot.y(), z), kWallEchoScale_m * reflectivity, 1};
    }
    case ObjectKind::Point:
      return Reflection{Vec3(obj.center_xy.x(), obj.center_xy.y(), obj.z_min_m), std::sqrt(obj.rcs_m2) * reflectivity,
                        2};
  }
  return std::nullopt;
}

}  // namespace

double beam_gain(double azimuth_rad, double elevation_rad, const SimOptions& sim) {
  const double ua = azimuth_rad / (sim.beam_azimuth_3db_deg * kDeg);
  const double ue = elevation_rad / (sim.beam_elevation_3db_deg * kDeg);
  return std::pow(10.0, -3.0 / 20.0 * (ua * ua + ue * ue));
}

std::optional<Echo> object_echo(const SceneObject& object, const Iso3& T_world_radar, const Vec3& v_world_radar_mps,
                                const RadarParams& params, const SimOptions& sim) {
  const Vec3 o_world = T_world_radar.translation();
  const std::optional<Reflection> refl = reflection_of(object, o_world);
  if (!refl) return std::nullopt;
  const Vec3 los_world = refl->p_world - o_world;
  const double range_m = los_world.norm();
  if (range_m < 1e-9 || range_m > params.max_range_m) return std::nullopt;
  const Vec3 q_radar = T_world_radar.linear().transpose() * los_world;
  if (q_radar.x() <= 0.0) return std::nullopt;  // behind the sensor
  Echo echo;
  echo.range_m = range_m;
  echo.azimuth_rad = std::atan2(q_radar.y(), q_radar.x());
  echo.elevation_rad = std::atan2(q_radar.z(), q_radar.head<2>().norm());
  echo.amplitude_v = sim.echo_scale_v * refl->strength * beam_gain(echo.azimuth_rad, echo.elevation_rad, sim) /
                     std::pow(range_m, refl->range_power);
  echo.closing_speed_mps = v_world_radar_mps.dot(los_world) / range_m;
  echo.surface_xy = refl->p_world.head<2>();
  echo.surface_z_m = refl->p_world.z();
  return echo;
}

std::vector<Echo> scene_echoes(const std::vector<SceneObject>& objects, const Iso3& T_world_radar,
                               const Vec3& v_world_radar_mps, const RadarParams& params, const SimOptions& sim) {
  std::vector<Echo> echoes;
  const Vec3 o_world = T_world_radar.translation();
  for (std::size_t i = 0; i < objects.size(); ++i) {
    std::optional<Echo> echo = object_echo(objects[i], T_world_radar, v_world_radar_mps, params, sim);
    if (!echo) continue;
    const Vec3 p_world(echo->surface_xy.x(), echo->surface_xy.y(), echo->surface_z_m);
    const double transmission = path_transmission(objects, static_cast<int>(i), o_world, p_world);
    if (transmission <= 0.0) continue;
    echo->object_index = static_cast<int>(i);
    echo->amplitude_v *= transmission;
    echoes.push_back(*echo);
  }
  return echoes;
}

}  // namespace omni
