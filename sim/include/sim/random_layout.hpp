#pragma once
// Seeded random scenes for the quality benchmark (radar_quality): per geometry a layout of cans,
// poles, chairs (four legs) and a wall or panel at a random position and angle, a random radar
// mount, a speed in [0.1, 0.3] m/s and odometry drift, written as scene YAML (sim/scene.hpp) and
// parsed by the scene loader, so every layout is a valid scene and can be saved and mapped
// again with `octo_server --source sim:FILE`.
//
// - side: a ground robot drives 3.5-5 m straight; one radar looks left or right (yaw +-90 deg,
//   +-10 deg of jitter); objects 0.4-2.6 m to that side, the wall or panel behind them.
// - forward: one radar looks ahead (yaw +-10 deg); objects on both sides, 0.3-1.5 m off the path,
//   and one or two reflectors straight ahead (within 0.3 m of the path line, beyond its end);
//   the wall beside the path converging on it ahead at 20-45 deg (a wall parallel to the path
//   echoes at 90 deg to the travel, outside a forward radar's view), or a panel across it ahead.
// - ring: a drone flies a triangle (inradius 1.6-2.2 m) in three passes at three heights in
//   [0.8, 2.0] m, its radar looking left (counter-clockwise) or right (clockwise) at the poles,
//   a bollard and a panel inside it (the configuration's slice band is 0.5-2.3 m).
// - two_sensor: a drone with two radars 0.4-0.6 m apart vertically, tilted +-8 deg so that their
//   beams cross, flies such a triangle at 1.2-1.4 m around poles, point reflectors at 1.1-1.4 m
//   and a panel (slice band 0.8-1.8 m).
// Every layout keeps objects apart (>= 0.35 m between centres), in front of the wall, off the
// path (ground robots keep 0.25 m to it) and within 3.5 m of it.

#include <cstdint>
#include <string>
#include <string_view>

#include "sim/scene.hpp"

namespace omni {

enum class LayoutGeometry { Side, Forward, Ring, TwoSensor };

// "side2d", "forward2d", "ring3d", "two_sensor3d" (the geometry.mode each is mapped with).
std::string_view layout_geometry_name(LayoutGeometry geometry);

struct RandomLayout {
  std::string yaml;  // the scene file
  Scene scene;       // yaml parsed; scene.radar_mounts holds the true mount of every radar
};

// The layout of `geometry` drawn from `seed`: the same seed gives the same layout on every
// platform (the generator uses its own uniform draws on std::mt19937_64, no std distributions).
RandomLayout random_layout(LayoutGeometry geometry, std::uint64_t seed);

}  // namespace omni
