#pragma once
// What a simulated scene really holds, for quality figures. Plain values, no I/O.

#include <string>
#include <vector>

#include "radar_io/types.hpp"

namespace omni {

enum class ObjectKind { Cylinder, Bar, Wall, Point };

// One scene object as a vertical extrusion in the world (map) frame.
struct TruthObject {
  std::string name;
  ObjectKind kind = ObjectKind::Point;
  std::string material;          // "metal", "drywall", "glass", "plastic", ...
  Vec2 center_xy = Vec2::Zero(); // cylinders, bars, points
  double radius_m = 0.0;         // cylinders, bars (0 for points)
  Vec2 a_xy = Vec2::Zero();      // walls: segment end points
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
  // and every degree of turn), for the observed region and plots.
  std::vector<Iso3> radar_path;
};

// Distance from p to the object's surface in the xy plane (0 inside a cylinder or on a wall).
double distance_to_surface_xy(const TruthObject& object, const Vec2& p);

}  // namespace omni
