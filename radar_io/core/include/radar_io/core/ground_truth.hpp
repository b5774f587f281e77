#pragma once
// What a simulated scene really holds, for quality figures. Plain values, no I/O.

#include <array>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "radar_io/core/types.hpp"

namespace omni {

enum class ObjectKind { Cylinder, Bar, Wall, Point };

// Every kind with its name in reports and figure data, written once.
inline constexpr std::array<std::pair<std::string_view, ObjectKind>, 4> kObjectKinds{{
    {"cylinder", ObjectKind::Cylinder},
    {"bar", ObjectKind::Bar},
    {"wall", ObjectKind::Wall},
    {"point", ObjectKind::Point},
}};

// The name of `kind` in kObjectKinds.
constexpr std::string_view object_kind_name(ObjectKind kind) {
  for (const auto& [name, k] : kObjectKinds)
    if (k == kind) return name;
  return "unknown";
}

// One scene object as a vertical extrusion in the world (map) frame.
struct TruthObject {
  std::string name;
  ObjectKind kind = ObjectKind::Point;
  std::string material;           // "metal", "drywall", "glass", "plastic", ...
  Vec2 center_xy = Vec2::Zero();  // cylinders, bars, points
  double radius_m = 0.0;          // cylinders, bars (0 for points)
  Vec2 a_xy = Vec2::Zero();       // walls: segment end points
  Vec2 b_xy = Vec2::Zero();
  double z_min_m = 0.0;
  double z_max_m = 0.0;
};

struct GroundTruth {
  std::vector<TruthObject> objects;
  // Surface points (world xy) where the simulator rendered an echo above the noise floor, in
  // range and field of view: what the radar could physically have seen. Deduplicated per cell of
  // `surface_cell_m`.
  std::vector<Vec2> seen_surface_xy;
  double surface_cell_m = 0.0;
  // True radar poses T_world_radar along the run (one at least every centimetre of radar travel
  // and every degree of turn), for the observed region and plots. Sensor 0 of a multi-sensor body.
  std::vector<Iso3> radar_path;
  // 3D: the seen surface points with their world height (the reflecting point of each echo),
  // deduplicated per cube of surface_cell_m; every sensor's echoes. seen_surface_xy holds the
  // same points projected (deduplicated per square).
  std::vector<Vec3> seen_surface_xyz;
  // The path of every sensor, index = Frame::sensor_index, each sampled like radar_path;
  // radar_paths[0] equals radar_path.
  std::vector<std::vector<Iso3>> radar_paths;
};

// Distance from p to the object's surface in the xy plane (0 inside a cylinder or on a wall).
double distance_to_surface_xy(const TruthObject& object, const Vec2& p);

// Distance in 3D from p to the object as a solid (a cylinder or wall extruded over
// [z_min_m, z_max_m], a point at its height): 0 inside or on it.
double distance_to_surface_xyz(const TruthObject& object, const Vec3& p);

}  // namespace omni
