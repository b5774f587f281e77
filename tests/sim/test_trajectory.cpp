// Analytic poses of straight segments, arcs and turns on the spot.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "sim/trajectory.hpp"

namespace omni {
namespace {

constexpr double kDeg = M_PI / 180.0;

TrajectorySegment straight(double length_m, double speed_mps) {
  TrajectorySegment s;
  s.kind = TrajectorySegment::Kind::Straight;
  s.length_m = length_m;
  s.speed_mps = speed_mps;
  return s;
}

TrajectorySegment arc(double radius_m, double angle_deg, double speed_mps) {
  TrajectorySegment s;
  s.kind = TrajectorySegment::Kind::Arc;
  s.radius_m = radius_m;
  s.angle_deg = angle_deg;
  s.speed_mps = speed_mps;
  return s;
}

TrajectorySegment turn(double angle_deg, double rate_deg_s) {
  TrajectorySegment s;
  s.kind = TrajectorySegment::Kind::Turn;
  s.angle_deg = angle_deg;
  s.rate_deg_s = rate_deg_s;
  return s;
}

void expect_pose(const Pose2& p, double x, double y, double yaw_deg) {
  EXPECT_NEAR(p.x_m, x, 1e-9);
  EXPECT_NEAR(p.y_m, y, 1e-9);
  EXPECT_NEAR(wrap_angle_rad(p.yaw_rad - yaw_deg * kDeg), 0.0, 1e-9);
}

TEST(Trajectory, StraightFromARotatedStart) {
  const Trajectory traj({{1.0, 2.0, 90.0 * kDeg}, {straight(3.0, 0.5)}});
  EXPECT_DOUBLE_EQ(traj.duration_s(), 6.0);
  EXPECT_DOUBLE_EQ(traj.length_m(), 3.0);
  expect_pose(traj.at(0.0), 1.0, 2.0, 90.0);
  expect_pose(traj.at(2.0), 1.0, 3.0, 90.0);
  expect_pose(traj.at(6.0), 1.0, 5.0, 90.0);
  expect_pose(traj.at(99.0), 1.0, 5.0, 90.0);  // clamped
  const Twist2 v = traj.velocity_at(1.0);
  EXPECT_NEAR(v.vx_mps, 0.0, 1e-12);
  EXPECT_NEAR(v.vy_mps, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(v.yaw_rate_rps, 0.0);
}

TEST(Trajectory, LeftAndRightArcs) {
  // Quarter circle of radius 1 to the left: from (0,0) heading +x to (1,1) heading +y.
  const double quarter_s = 0.5 * M_PI / 0.2;
  const Trajectory left({{}, {arc(1.0, 90.0, 0.2)}});
  EXPECT_NEAR(left.duration_s(), quarter_s, 1e-12);
  expect_pose(left.at(quarter_s), 1.0, 1.0, 90.0);
  expect_pose(left.at(quarter_s / 2), std::sin(M_PI / 4), 1.0 - std::cos(M_PI / 4), 45.0);
  EXPECT_NEAR(left.velocity_at(1.0).yaw_rate_rps, 0.2, 1e-12);

  const Trajectory right({{}, {arc(1.0, -90.0, 0.2)}});
  expect_pose(right.at(quarter_s), 1.0, -1.0, -90.0);
  EXPECT_NEAR(right.velocity_at(1.0).yaw_rate_rps, -0.2, 1e-12);
  const Twist2 v = right.velocity_at(quarter_s / 2);
  EXPECT_NEAR(v.vx_mps, 0.2 * std::cos(M_PI / 4), 1e-12);
  EXPECT_NEAR(v.vy_mps, -0.2 * std::sin(M_PI / 4), 1e-12);
}

TEST(Trajectory, TurnOnTheSpotThenDriveBack) {
  const Trajectory traj({{}, {straight(2.0, 0.2), turn(180.0, 30.0), straight(1.0, 0.25)}});
  EXPECT_NEAR(traj.duration_s(), 10.0 + 6.0 + 4.0, 1e-12);
  EXPECT_DOUBLE_EQ(traj.length_m(), 3.0);
  expect_pose(traj.at(10.0), 2.0, 0.0, 0.0);
  expect_pose(traj.at(13.0), 2.0, 0.0, 90.0);
  EXPECT_NEAR(traj.velocity_at(13.0).yaw_rate_rps, 30.0 * kDeg, 1e-12);
  EXPECT_DOUBLE_EQ(traj.velocity_at(13.0).vx_mps, 0.0);
  expect_pose(traj.at(16.0), 2.0, 0.0, 180.0);
  expect_pose(traj.at(18.0), 1.5, 0.0, 180.0);
  expect_pose(traj.at(20.0), 1.0, 0.0, 180.0);
}

TEST(Trajectory, ArcThenStraightContinuesTangentially) {
  const Trajectory traj({{}, {arc(0.5, 180.0, 0.1), straight(1.0, 0.1)}});
  const double arc_s = M_PI * 0.5 / 0.1;
  expect_pose(traj.at(arc_s), 0.0, 1.0, 180.0);
  expect_pose(traj.at(arc_s + 5.0), -0.5, 1.0, 180.0);
}

TEST(Trajectory, RejectsDegenerateSegments) {
  EXPECT_THROW(Trajectory({{}, {}}), std::invalid_argument);
  EXPECT_THROW(Trajectory({{}, {straight(0.0, 0.2)}}), std::invalid_argument);
  EXPECT_THROW(Trajectory({{}, {straight(1.0, -0.2)}}), std::invalid_argument);
  EXPECT_THROW(Trajectory({{}, {arc(1.0, 0.0, 0.2)}}), std::invalid_argument);
  EXPECT_THROW(Trajectory({{}, {turn(90.0, 0.0)}}), std::invalid_argument);
}

}  // namespace
}  // namespace omni
