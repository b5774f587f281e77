#pragma once
// A simulated world: objects, the robot's trajectory, odometry noise and an optional radar mount.
//
// Scene YAML (every key is checked; unknown keys, wrong types and bad values are errors):
//
//   name: side_cans                      # optional, default: the file name without extension
//   objects:                             # required, may be empty
//     - {type: cylinder, name: can_1, x: 1.0, y: 0.6, radius_m: 0.033,
//        z_min_m: 0.0, z_max_m: 0.6, material: metal}
//     - {type: bar, name: chair_leg_1, x: 1.2, y: 0.5, radius_m: 0.012,
//        z_min_m: 0.0, z_max_m: 0.45, material: metal}
//     - {type: wall, name: glass_wall, from: [0.0, 1.5], to: [4.0, 1.5],
//        z_min_m: 0.0, z_max_m: 2.0, material: glass}
//     - {type: point, name: reflector, x: 2.0, y: 1.0, z: 0.2, rcs_m2: 0.01}
//   trajectory:                          # required
//     start: {x: 0.0, y: 0.0, z: 0.0, yaw_deg: 0.0}          # optional, each key defaults to 0
//     segments:                                              # required, at least one
//       - {type: straight, length_m: 3.0, speed_mps: 0.2}
//       - {type: arc, radius_m: 1.0, angle_deg: 90, speed_mps: 0.2}  # positive = left turn
//       - {type: turn, angle_deg: 180, rate_deg_s: 30}               # turn on the spot
//       - {type: straight, length_m: 3.0, speed_mps: 0.4, climb_mps: 0.1}  # 3D: climbs
//       - {type: arc, radius_m: 1.0, angle_deg: 90, speed_mps: 0.3, dz_m: -0.5}  # descends
//       - {type: climb, dz_m: 0.6, speed_mps: 0.3}            # vertical only (drones)
//       - {type: hover, duration_s: 2.0}                      # stands still
//   odometry_noise: {translation_per_m: 0.005, yaw_deg_per_m: 0.2}  # optional random walk
//   radar_mount: {x: 0.1, y: 0.0, z: 0.15, roll_deg: 0, pitch_deg: 0, yaw_deg: 90,
//                 inverted: false}       # optional (keys default to 0 / false, angles in
//                                        # [-360, 360] as radar.mount.*); absent -> the
//                                        # configuration's mount is used (sensor 0)
//   radar_mounts:                        # optional, instead of radar_mount: the true mount of
//     - {y: 0.1, yaw_deg: 90}            # every radar on the body, in sensor_index order; the
//     - {y: -0.1, yaw_deg: -90}          # configuration must describe as many sensors
//
// Trajectory: straight, arc and turn take an optional vertical motion, climb_mps (m/s, up
// positive) or dz_m (height change over the segment), not both; length_m, speed_mps and radius_m
// are horizontal, so climbing never changes a segment's duration. climb: dz_m (non-zero) at
// speed_mps (> 0); hover: duration_s (> 0). Heights are base_footprint's world z; old scenes
// without z stay on the floor (z = 0).
//
// Object keys: name (optional, default "<type>_<index>"); material (optional, default metal;
// one of sim/materials.hpp); cylinder / bar: x, y, radius_m (> 0), z_max_m, optional z_min_m
// (default 0, must be < z_max_m); wall: from, to ([x, y], distinct), z_max_m, optional z_min_m;
// point: x, y, z, rcs_m2 (> 0, metal-equivalent cross-section; material scales it).
// Cylinders and bars share one geometry (a bar is a thin vertical rod such as a chair leg).

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "radar_io/core/ground_truth.hpp"
#include "radar_io/core/mount.hpp"
#include "sim/trajectory.hpp"

namespace YAML {
class Node;
}

namespace omni {

// A scene object with the extra values the echo model needs. Points have z_min_m = z_max_m = z.
struct SceneObject : TruthObject {
  double rcs_m2 = 0.0;  // points only
};

// Random-walk std-devs of the odometry error after one metre of base travel.
struct OdometryNoise {
  double translation_per_m = 0.0;  // metres, per axis of the base frame
  double yaw_deg_per_m = 0.0;      // degrees
};

struct Scene {
  std::string name;
  std::string path;  // the file it was loaded from ("" when parsed from a node)
  std::vector<SceneObject> objects;
  TrajectorySpec trajectory;
  std::optional<OdometryNoise> odometry_noise;
  std::optional<RadarMount> radar_mount;  // overrides the configuration's mount when set
  std::vector<RadarMount> radar_mounts;   // when non-empty: overrides every sensor's mount
};

// A scene file that cannot be used; the message names the file and the key path, e.g.
// "config/scenes/x.yaml: objects[2].radius_m: must be > 0 (got -0.1)".
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads and validates a scene file. Throws SceneError.
Scene load_scene(const std::string& path);

// Validates a parsed YAML document; `name_for_errors` prefixes every message (usually the path).
// Throws SceneError.
Scene parse_scene(const YAML::Node& root, const std::string& name_for_errors);

// Parses YAML text (for tests and embedded scenes). Throws SceneError, also for syntax errors.
Scene parse_scene_text(const std::string& yaml_text, const std::string& name_for_errors);

}  // namespace omni
