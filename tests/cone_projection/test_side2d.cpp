// Side-looking 2D reprojection: geometry properties over range, alpha, heading and mount side.
#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

#include "cone_projection/side2d.hpp"

namespace omni {
namespace {

constexpr double kDeg = M_PI / 180.0;

Detection make_detection(double range_m, double alpha_deg, double heading_deg, int mount_side) {
  Detection d;
  d.range_m = range_m;
  d.ratio = std::cos(alpha_deg * kDeg);
  d.p_world_radar = Vec3(1.0, -2.0, 0.2);
  d.v_dir_world = Vec3(std::cos(heading_deg * kDeg), std::sin(heading_deg * kDeg), 0.0);
  const double yaw = (heading_deg + 90.0 * mount_side) * kDeg;
  d.q_world_radar = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Vec3::UnitZ()));
  return d;
}

using Params = std::tuple<double, double, double, int>;  // range, alpha, heading, side
class Side2dGeometry : public ::testing::TestWithParam<Params> {};

TEST_P(Side2dGeometry, PointAtRangeAndAlphaOnTheMountedSide) {
  const auto [range_m, alpha_deg, heading_deg, side] = GetParam();
  const Detection d = make_detection(range_m, alpha_deg, heading_deg, side);
  ProjectionOptions opt;
  const auto result = project_side2d(d, opt);
  ASSERT_TRUE(result.p_world) << static_cast<int>(result.reject);
  const Vec3 los = *result.p_world - d.p_world_radar;
  EXPECT_NEAR(los.norm(), range_m, 1e-9);
  EXPECT_NEAR(los.z(), 0.0, 1e-12);
  EXPECT_NEAR(std::acos(los.normalized().dot(d.v_dir_world)) / kDeg, alpha_deg, 1e-6);
  if (alpha_deg > 0.0 && alpha_deg < 180.0) {
    EXPECT_EQ(d.v_dir_world.cross(los).z() > 0.0 ? 1 : -1, side);
  }
}

INSTANTIATE_TEST_SUITE_P(Sweep, Side2dGeometry,
                         ::testing::Combine(::testing::Values(0.35, 1.0, 2.5, 4.0),
                                            ::testing::Values(15.0, 45.0, 90.0, 120.0, 165.0),
                                            ::testing::Values(0.0, 37.0, 90.0, -135.0, 180.0),
                                            ::testing::Values(1, -1)));

TEST(Side2d, RejectsOutsideTheFieldOfView) {
  ProjectionOptions opt;
  opt.fov_azimuth_deg = 60.0;  // boresight at 90 deg from the velocity: alpha in [30, 150]
  EXPECT_EQ(project_side2d(make_detection(1.0, 20.0, 0.0, 1), opt).reject, ProjectionReject::OutsideFov);
  EXPECT_TRUE(project_side2d(make_detection(1.0, 40.0, 0.0, 1), opt).p_world);
  EXPECT_EQ(project_side2d(make_detection(1.0, 160.0, 0.0, -1), opt).reject, ProjectionReject::OutsideFov);
}

TEST(Side2d, ForwardLookingIsAmbiguousWithoutDoa) {
  Detection d = make_detection(1.0, 45.0, 0.0, 1);
  d.q_world_radar = Eigen::Quaterniond::Identity();  // boresight along the velocity
  EXPECT_EQ(project_side2d(d, ProjectionOptions{}).reject, ProjectionReject::AmbiguousSide);
  EXPECT_EQ(looking_side(d.v_dir_world, d.q_world_radar, 10.0), 0);
}

TEST(Side2d, UsesTheRadarVelocityNotItsHeading) {
  // Radar yawed 60 deg left of its travel (a turn with a lever arm): still the left side,
  // and alpha is measured from the velocity.
  Detection d = make_detection(2.0, 70.0, 10.0, 1);
  d.q_world_radar = Eigen::Quaterniond(Eigen::AngleAxisd(70.0 * kDeg, Vec3::UnitZ()));
  const auto r = project_side2d(d, ProjectionOptions{});
  ASSERT_TRUE(r.p_world);
  const Vec3 los = (*r.p_world - d.p_world_radar).normalized();
  EXPECT_NEAR(std::acos(los.dot(d.v_dir_world)) / kDeg, 70.0, 1e-6);
}

TEST(Side2d, NoMotionIsRejected) {
  Detection d = make_detection(1.0, 45.0, 0.0, 1);
  d.v_dir_world = Vec3::UnitZ();
  EXPECT_EQ(project_side2d(d, ProjectionOptions{}).reject, ProjectionReject::NoMotion);
}

}  // namespace
}  // namespace omni
