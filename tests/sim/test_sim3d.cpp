// 3D trajectories: climbing straights, helices, vertical climbs and hovers, level trajectories
// unchanged, and the scene syntax for heights, climbs and several radar mounts.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/scene.hpp"
#include "sim/trajectory.hpp"

namespace omni {
namespace {

constexpr double kDeg = M_PI / 180.0;

TrajectorySegment segment(TrajectorySegment::Kind kind) {
  TrajectorySegment s;
  s.kind = kind;
  return s;
}

TEST(Trajectory3d, ClimbingStraightKeepsItsDurationAndHeading) {
  TrajectorySegment s = segment(TrajectorySegment::Kind::Straight);
  s.length_m = 2.0;
  s.speed_mps = 0.5;
  s.climb_mps = 0.1;
  const Trajectory traj({{1.0, 2.0, 90.0 * kDeg}, {s}, 1.0});
  EXPECT_DOUBLE_EQ(traj.duration_s(), 4.0);
  EXPECT_NEAR(traj.length_m(), std::hypot(2.0, 0.4), 1e-12);
  const Iso3 T = traj.T_world_base(2.0);
  EXPECT_NEAR((T.translation() - Vec3(1.0, 3.0, 1.2)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((T.linear() * Vec3::UnitX() - Vec3::UnitY()).norm(), 0.0, 1e-12);  // heading 90
  EXPECT_NEAR((T.linear() * Vec3::UnitZ() - Vec3::UnitZ()).norm(), 0.0, 1e-12);  // level
  EXPECT_NEAR(traj.z_at(99.0), 1.4, 1e-12);                                      // clamped
  const Twist2 v = traj.velocity_at(1.0);
  EXPECT_NEAR(v.vx_mps, 0.0, 1e-12);
  EXPECT_NEAR(v.vy_mps, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(v.vz_mps, 0.1);
}

TEST(Trajectory3d, HelixClimbAndHover) {
  TrajectorySegment helix = segment(TrajectorySegment::Kind::Arc);
  helix.radius_m = 1.0;
  helix.angle_deg = 90.0;
  helix.speed_mps = 0.5;
  helix.dz_m = -0.5;  // descends 0.5 m over the quarter circle
  TrajectorySegment climb = segment(TrajectorySegment::Kind::Climb);
  climb.dz_m = 0.6;
  climb.speed_mps = 0.3;
  TrajectorySegment hover = segment(TrajectorySegment::Kind::Hover);
  hover.duration_s = 1.5;
  const Trajectory traj({{0.0, 0.0, 0.0}, {helix, climb, hover}, 2.0});
  const double arc_s = 0.5 * M_PI / 0.5;
  EXPECT_NEAR(traj.duration_s(), arc_s + 2.0 + 1.5, 1e-12);
  EXPECT_NEAR(traj.length_m(), std::hypot(0.5 * M_PI, 0.5) + 0.6, 1e-12);
  // Half way round the helix: planar as a level arc, half the descent.
  const Pose2 mid = traj.at(arc_s / 2);
  EXPECT_NEAR(mid.x_m, std::sin(M_PI / 4), 1e-12);
  EXPECT_NEAR(mid.y_m, 1.0 - std::cos(M_PI / 4), 1e-12);
  EXPECT_NEAR(traj.z_at(arc_s / 2), 1.75, 1e-12);
  EXPECT_NEAR(traj.velocity_at(arc_s / 2).vz_mps, -0.5 / arc_s, 1e-12);
  // The climb: straight up at the arc's end point, heading kept.
  const Twist2 up = traj.velocity_at(arc_s + 1.0);
  EXPECT_DOUBLE_EQ(up.vx_mps, 0.0);
  EXPECT_DOUBLE_EQ(up.yaw_rate_rps, 0.0);
  EXPECT_DOUBLE_EQ(up.vz_mps, 0.3);
  EXPECT_NEAR(traj.z_at(arc_s + 1.0), 1.8, 1e-12);
  EXPECT_NEAR(traj.at(arc_s + 1.0).x_m, 1.0, 1e-12);
  EXPECT_NEAR(traj.at(arc_s + 1.0).yaw_rad, 90.0 * kDeg, 1e-12);
  // The hover: still, at the top.
  const Twist2 still = traj.velocity_at(arc_s + 2.5);
  EXPECT_EQ(still.vx_mps + still.vy_mps + still.vz_mps + still.yaw_rate_rps, 0.0);
  EXPECT_NEAR(traj.z_at(arc_s + 3.0), 2.1, 1e-12);
}

TEST(Trajectory3d, LevelTrajectoriesStayOnTheFloor) {
  TrajectorySegment turn = segment(TrajectorySegment::Kind::Turn);
  turn.angle_deg = -45.0;
  turn.rate_deg_s = 15.0;
  TrajectorySegment s = segment(TrajectorySegment::Kind::Straight);
  s.length_m = 1.0;
  s.speed_mps = 0.2;
  const Trajectory traj({{0.5, -0.5, 0.3}, {turn, s}});
  for (double t = 0.0; t <= traj.duration_s(); t += 0.37) {
    EXPECT_EQ(traj.z_at(t), 0.0);
    EXPECT_EQ(traj.velocity_at(t).vz_mps, 0.0);
    EXPECT_TRUE(traj.T_world_base(t).matrix() == to_iso3(traj.at(t)).matrix());
  }
}

TEST(Trajectory3d, RejectsContradictoryClimbs) {
  TrajectorySegment s = segment(TrajectorySegment::Kind::Straight);
  s.length_m = 1.0;
  s.speed_mps = 0.2;
  s.climb_mps = 0.1;
  s.dz_m = 0.2;
  EXPECT_THROW(Trajectory({{}, {s}}), std::invalid_argument);
  TrajectorySegment flat_climb = segment(TrajectorySegment::Kind::Climb);
  flat_climb.speed_mps = 0.2;
  EXPECT_THROW(Trajectory({{}, {flat_climb}}), std::invalid_argument);
  TrajectorySegment hover = segment(TrajectorySegment::Kind::Hover);
  hover.duration_s = 1.0;
  hover.climb_mps = 0.1;
  EXPECT_THROW(Trajectory({{}, {hover}}), std::invalid_argument);
  hover.climb_mps = 0.0;
  EXPECT_NO_THROW(Trajectory({{}, {hover}}));
}

constexpr const char* kDroneScene = R"(
objects: []
trajectory:
  start: {x: 1.0, z: 0.8, yaw_deg: 90}
  segments:
    - {type: straight, length_m: 2.0, speed_mps: 0.5, climb_mps: 0.1}
    - {type: turn, angle_deg: 120, rate_deg_s: 30, dz_m: 0.6}
    - {type: climb, dz_m: -0.4, speed_mps: 0.2}
    - {type: hover, duration_s: 2.0}
radar_mounts:
  - {y: 0.05, yaw_deg: 90}
  - {z: -0.2, yaw_deg: 90, pitch_deg: 30, inverted: true}
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

std::string scene_error(const std::string& yaml) {
  try {
    parse_scene_text(yaml, "drone.yaml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Scene3d, ParsesHeightsClimbsAndSeveralMounts) {
  const Scene scene = parse_scene_text(kDroneScene, "drone.yaml");
  EXPECT_DOUBLE_EQ(scene.trajectory.start_z_m, 0.8);
  ASSERT_EQ(scene.trajectory.segments.size(), 4u);
  EXPECT_DOUBLE_EQ(scene.trajectory.segments[0].climb_mps, 0.1);
  EXPECT_DOUBLE_EQ(scene.trajectory.segments[1].dz_m, 0.6);
  EXPECT_EQ(scene.trajectory.segments[2].kind, TrajectorySegment::Kind::Climb);
  EXPECT_EQ(scene.trajectory.segments[3].kind, TrajectorySegment::Kind::Hover);
  const Trajectory traj(scene.trajectory);
  EXPECT_NEAR(traj.duration_s(), 4.0 + 4.0 + 2.0 + 2.0, 1e-12);
  EXPECT_NEAR(traj.z_at(traj.duration_s()), 0.8 + 0.4 + 0.6 - 0.4, 1e-12);
  ASSERT_EQ(scene.radar_mounts.size(), 2u);
  EXPECT_FALSE(scene.radar_mount);
  EXPECT_DOUBLE_EQ(scene.radar_mounts[1].pitch_deg, 30.0);
  EXPECT_TRUE(scene.radar_mounts[1].inverted);
}

TEST(Scene3d, ErrorsNameTheKey) {
  EXPECT_EQ(scene_error(replaced(kDroneScene, "climb_mps: 0.1", "climb_mps: 0.1, dz_m: 1")),
            "drone.yaml: trajectory.segments[0].dz_m: give climb_mps or dz_m, not both");
  EXPECT_EQ(scene_error(replaced(kDroneScene, "dz_m: -0.4", "dz_m: 0")),
            "drone.yaml: trajectory.segments[2].dz_m: must be non-zero");
  EXPECT_NE(scene_error(replaced(kDroneScene, "duration_s: 2.0", "duration_s: 2.0, dz_m: 1"))
                .find("trajectory.segments[3].dz_m: unknown key"),
            std::string::npos);
  EXPECT_EQ(scene_error(replaced(kDroneScene, "radar_mounts:", "radar_mount: {}\nradar_mounts:")),
            "drone.yaml: radar_mounts: give radar_mount or radar_mounts, not both");
  EXPECT_NE(
      scene_error(replaced(kDroneScene, "pitch_deg: 30", "tilt_deg: 30")).find("radar_mounts[1].tilt_deg: unknown key"),
      std::string::npos);
  EXPECT_EQ(scene_error("objects: []\ntrajectory: {segments: [{type: hover, duration_s: 1}]}\n"
                        "radar_mounts: []\n"),
            "drone.yaml: radar_mounts: must be a non-empty list of mounts");
}

}  // namespace
}  // namespace omni
