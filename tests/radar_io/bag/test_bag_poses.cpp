// Poses of a recording: interpolation, odometry screening, map -> odom -> base -> radar
// composition and the radar's own mileage, against hand-computed values.

#include <gtest/gtest.h>

#include <cmath>

#include "doppler/binning.hpp"
#include "radar_io/bag/poses.hpp"
#include "radar_io/core/mileage.hpp"
#include "radar_io/core/mount.hpp"
#include "radar_io/core/pose2.hpp"
#include "radar_io/pose/filter.hpp"

namespace omni {
namespace {

Iso3 planar(double x, double y, double yaw_deg) {
  return to_iso3({x, y, yaw_deg * M_PI / 180.0});
}

double yaw_deg_of(const Iso3& T) {
  return std::atan2(T.linear()(1, 0), T.linear()(0, 0)) * 180.0 / M_PI;
}

StampedTransform record(double t, double x, double y, double yaw_deg) {
  StampedTransform r;
  r.stamp_s = t;
  r.position = Vec3(x, y, 0.0);
  r.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * M_PI / 180.0, Vec3::UnitZ()));
  return r;
}

TEST(PoseInterpolation, EndpointsExactAndMidpointHalfway) {
  const Iso3 a = planar(1.0, 2.0, 10.0), b = planar(3.0, -2.0, 70.0);
  EXPECT_TRUE(interpolate_pose(a, b, 0.0).isApprox(a, 0.0));
  EXPECT_TRUE(interpolate_pose(a, b, 1.0).isApprox(b, 0.0));
  const Iso3 m = interpolate_pose(a, b, 0.25);
  EXPECT_NEAR(m.translation().x(), 1.5, 1e-12);
  EXPECT_NEAR(m.translation().y(), 1.0, 1e-12);
  EXPECT_NEAR(yaw_deg_of(m), 25.0, 1e-9);  // slerp about one axis: the angle interpolates linearly
}

TEST(PoseInterpolation, SlerpTakesTheShortWayAcrossMinus180) {
  const Iso3 m = interpolate_pose(planar(0, 0, 170.0), planar(0, 0, -170.0), 0.5);
  EXPECT_NEAR(std::abs(yaw_deg_of(m)), 180.0, 1e-9);
}

TEST(PoseTrack, InterpolatesInsideHoldsOutsideRejectsDisorder) {
  PoseTrack track;
  EXPECT_FALSE(track.at(0.0));
  EXPECT_TRUE(track.at_or_hold(5.0).isApprox(Iso3::Identity()));
  ASSERT_TRUE(track.push(1.0, planar(0, 0, 0)));
  ASSERT_TRUE(track.push(2.0, planar(1, 0, 90)));
  EXPECT_FALSE(track.push(2.0, planar(5, 5, 0)));  // not after the last stamp
  EXPECT_FALSE(track.push(std::nan(""), planar(5, 5, 0)));
  ASSERT_TRUE(track.push(4.0, planar(1, 2, 90)));
  EXPECT_TRUE(track.at(2.0)->isApprox(planar(1, 0, 90), 0.0));  // a sample's own pose at its stamp
  EXPECT_NEAR(track.at(1.5)->translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(yaw_deg_of(*track.at(1.5)), 45.0, 1e-9);
  EXPECT_NEAR(track.at(3.0)->translation().y(), 1.0, 1e-12);
  EXPECT_FALSE(track.at(0.999));
  EXPECT_FALSE(track.at(4.001));
  EXPECT_TRUE(track.at_or_hold(0.0).isApprox(planar(0, 0, 0)));
  EXPECT_TRUE(track.at_or_hold(9.0).isApprox(planar(1, 2, 90)));
  track.forget_before(3.0);  // keeps the sample at 2 s, the last at or before 3 s
  EXPECT_EQ(track.size(), 2u);
  EXPECT_NEAR(track.at(3.0)->translation().y(), 1.0, 1e-12);
  EXPECT_FALSE(track.at(1.5));
}

TEST(PoseFilter, DropsRepeatsBrokenValuesAndBackwardsTime) {
  PoseFilter filter(0.005);
  Iso3 T;
  EXPECT_EQ(filter.check(record(1.000, 0.1, 0, 0), T), PoseVerdict::Accepted);
  EXPECT_EQ(filter.check(record(1.0005, 0.1, 0, 0), T), PoseVerdict::Repeat);   // Kobuki's repeat
  EXPECT_EQ(filter.check(record(0.9990, 0.1, 0, 0), T), PoseVerdict::Repeat);   // also just before
  EXPECT_EQ(filter.check(record(1.020, 0.1, 0, 0), T), PoseVerdict::Accepted);  // standing still
  EXPECT_EQ(filter.check(record(1.030, std::nan(""), 0, 0), T), PoseVerdict::Invalid);
  StampedTransform zero_q = record(1.040, 0.2, 0, 0);
  zero_q.orientation = Eigen::Quaterniond(0, 0, 0, 0);
  EXPECT_EQ(filter.check(zero_q, T), PoseVerdict::Invalid);
  EXPECT_EQ(filter.check(record(std::numeric_limits<double>::infinity(), 0.2, 0, 0), T), PoseVerdict::Invalid);
  EXPECT_EQ(filter.check(record(0.500, 0.3, 0, 0), T), PoseVerdict::NotIncreasing);
  EXPECT_EQ(filter.check(record(1.020, 0.3, 0, 0), T), PoseVerdict::NotIncreasing);  // same stamp, new values
  StampedTransform slightly_off = record(1.060, 0.3, 0, 30);
  slightly_off.orientation.coeffs() *= 1.002;  // within tf2's tolerance: normalised
  ASSERT_EQ(filter.check(slightly_off, T), PoseVerdict::Accepted);
  EXPECT_NEAR(yaw_deg_of(T), 30.0, 1e-9);
  EXPECT_NEAR(Eigen::Quaterniond(T.rotation()).norm(), 1.0, 1e-12);
  const PoseFilterCounts& c = filter.counts();
  EXPECT_EQ(c.accepted, 3);
  EXPECT_EQ(c.repeats, 2);
  EXPECT_EQ(c.invalid, 3);
  EXPECT_EQ(c.not_increasing, 2);
  EXPECT_THROW(PoseFilter(-1.0), std::invalid_argument);
}

TEST(BagPoses, ComposesMapOdomWithOdometryAndMount) {
  RadarMount mount;
  mount.y = 0.15;
  mount.yaw_deg = 90.0;
  BagPoses poses(mount.T_base_radar());
  poses.odometry().push(10.0, planar(1.0, 0.0, 0.0));
  poses.odometry().push(12.0, planar(3.0, 0.0, 0.0));
  EXPECT_FALSE(poses.T_map_base(9.0));
  EXPECT_FALSE(poses.T_map_base(12.5));
  // No correction: map == odom.
  EXPECT_TRUE(poses.T_map_base(11.0)->isApprox(planar(2.0, 0.0, 0.0), 1e-12));
  // A correction (1, 2, 90 deg) held before its first and after its last sample, interpolated
  // between: at 11 s it is halfway to (1, 3, 90 deg).
  poses.map_odom().push(10.5, planar(1.0, 2.0, 90.0));
  poses.map_odom().push(11.5, planar(1.0, 4.0, 90.0));
  EXPECT_TRUE(poses.T_map_base(10.0)->isApprox(planar(1.0, 3.0, 90.0), 1e-12));  // (1,2) + R90 (1,0)
  EXPECT_TRUE(poses.T_map_base(11.0)->isApprox(planar(1.0, 5.0, 90.0), 1e-12));  // (1,3) + R90 (2,0)
  EXPECT_TRUE(poses.T_map_base(12.0)->isApprox(planar(1.0, 7.0, 90.0), 1e-12));  // (1,4) + R90 (3,0)
  // The radar 0.15 m left of the base looking left: in the map at base + R90 (0, 0.15), yaw 180.
  EXPECT_TRUE(poses.T_map_radar(11.0)->isApprox(planar(0.85, 5.0, 180.0), 1e-12));
}

// The robot turns 90 deg on the spot in 1 s (two odometry messages); the radar sits on a 0.15 m
// lever arm. Interpolated at N sweep stamps, the radar's positions lie on the 0.15 m circle, so
// its mileage is N chords of 2 r sin(pi / (4 N)), close to the arc r pi / 2, not the chord
// r sqrt(2) between the end points, and the base's own path length is 0. The pipeline's binner
// sums chords of doppler.mileage_chord_m (2 cm): c^2 / (24 r^2) = 0.07 % short of the arc.
TEST(RadarMileage, TurnOnTheSpotMovesTheRadarOnItsLeverArm) {
  RadarMount mount;
  mount.y = 0.15;
  mount.yaw_deg = 90.0;
  BagPoses poses(mount.T_base_radar());
  poses.odometry().push(0.0, planar(0, 0, 0));
  poses.odometry().push(1.0, planar(0, 0, 90));
  constexpr int kSteps = 100;
  RadarMileage mileage;
  SweepBinner binner(DopplerOptions{});
  DopplerOptions by_steps;
  by_steps.mileage_chord_m = 0.0;
  SweepBinner binner_by_steps(by_steps);
  RangeProfile empty;
  for (int i = 0; i <= kSteps; ++i) {
    const Iso3 T = *poses.T_map_radar(static_cast<double>(i) / kSteps);
    EXPECT_NEAR(T.translation().head<2>().norm(), 0.15, 1e-12);
    mileage.add(T);
    binner.push(static_cast<double>(i) / kSteps, T, empty);
    binner_by_steps.push(static_cast<double>(i) / kSteps, T, empty);
  }
  const double r = 0.15;
  EXPECT_NEAR(mileage.mileage_m(), kSteps * 2.0 * r * std::sin(M_PI / (4.0 * kSteps)), 1e-12);
  EXPECT_NEAR(mileage.mileage_m(), r * M_PI / 2.0, 1e-5);
  EXPECT_NEAR(binner_by_steps.mileage_m(), mileage.mileage_m(), 1e-12);  // the pipeline's mileage is the same path
  EXPECT_NEAR(binner.mileage_m(), r * M_PI / 2.0, 1e-3 * r * M_PI / 2.0);

  // The velocity direction from the same positions: halfway (45 deg) the radar at
  // r (-sin 45, cos 45) moves along (-cos 45, -sin 45), perpendicular to its lever arm.
  const Vec3 a = poses.T_map_radar(0.499)->translation(), b = poses.T_map_radar(0.501)->translation();
  const Vec3 v = (b - a).normalized();
  EXPECT_NEAR(v.x(), -std::cos(M_PI / 4), 1e-6);
  EXPECT_NEAR(v.y(), -std::sin(M_PI / 4), 1e-6);
}

// Straight 1 m at 0.5 m/s, then the 90 deg left turn on the spot in 1 s, odometry at 10 Hz and
// sweeps at 200 Hz: the radar's mileage is 1 m + 0.15 pi / 2 (the base's would be 1 m).
TEST(RadarMileage, DriveThenTurnAddsTheLeverArmArc) {
  RadarMount mount;
  mount.y = 0.15;
  mount.yaw_deg = 90.0;
  BagPoses poses(mount.T_base_radar());
  for (int i = 0; i <= 20; ++i) poses.odometry().push(0.1 * i, planar(0.05 * i, 0.0, 0.0));
  for (int i = 1; i <= 10; ++i) poses.odometry().push(2.0 + 0.1 * i, planar(1.0, 0.0, 9.0 * i));
  RadarMileage mileage;
  for (int i = 0; i <= 600; ++i) mileage.add(*poses.T_map_radar(i / 200.0));
  EXPECT_NEAR(mileage.mileage_m(), 1.0 + 0.15 * M_PI / 2.0, 1e-5);
}

}  // namespace
}  // namespace omni
