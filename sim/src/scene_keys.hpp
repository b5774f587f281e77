#pragma once
// The key tables of a scene file's maps (format in sim/scene.hpp), read by the YAML key engine
// (radar_io/config) in its Yaml syntax. Private to the scene loader.

#include "radar_io/core/option_keys.hpp"
#include "sim/scene.hpp"

namespace omni {

// trajectory.start, before it becomes a Pose2.
struct TrajectoryStart {
  double x = 0.0, y = 0.0, z = 0.0, yaw_deg = 0.0;
};

// The document root: name, and the maps and lists the loader reads itself (Node keys).
const OptionKeys<Scene>& scene_root_keys();
// objects[i] by type: cylinder and bar, wall, point. Defaults: name and material set by the loader.
const OptionKeys<SceneObject>& round_object_keys();
const OptionKeys<SceneObject>& wall_object_keys();
const OptionKeys<SceneObject>& point_object_keys();
// trajectory, trajectory.start, trajectory.segments[i] by type.
const OptionKeys<TrajectorySpec>& trajectory_keys();
const OptionKeys<TrajectoryStart>& trajectory_start_keys();
const OptionKeys<TrajectorySegment>& segment_keys(TrajectorySegment::Kind kind);
// odometry_noise.
const OptionKeys<OdometryNoise>& odometry_noise_keys();

}  // namespace omni
