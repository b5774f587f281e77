// forward2d: a known side gives one point; an unknown side splits over the mirror pair or skips.
#include <gtest/gtest.h>

#include "cone_projection/forward2d.hpp"
#include "support/cone_geometry_fixtures.hpp"

namespace omni {
namespace {

using namespace testing_geo;

Detection forward_detection(double alpha_deg, double yaw_deg) {
  return detection_at(2.0, alpha_deg, Vec3(0.5, 0.5, 0.2), mount_rotation(yaw_deg, 0, 0), Vec3::UnitX());
}

Vec3 at_angle(const Detection& d, double angle_deg) {
  return d.p_world_radar + d.range_m * Vec3(std::cos(angle_deg * kDeg), std::sin(angle_deg * kDeg), 0.0);
}

TEST(Forward2d, KnownSideGivesThePointAtPlusOrMinusAlpha) {
  const Detection d = forward_detection(35.0, 0.0);
  ProjectionOptions opt;
  const Forward2dResult left = project_forward2d(d, PathSide::Left, opt);
  ASSERT_EQ(left.points.size(), 1u);
  EXPECT_LT((left.points[0].p_world - at_angle(d, 35.0)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(left.points[0].weight, 1.0);
  const Forward2dResult right = project_forward2d(d, PathSide::Right, opt);
  ASSERT_EQ(right.points.size(), 1u);
  EXPECT_LT((right.points[0].p_world - at_angle(d, -35.0)).norm(), 1e-12);
}

TEST(Forward2d, UnknownSideSplitsOverTheMirrorPair) {
  const Detection d = forward_detection(35.0, 0.0);
  ProjectionOptions opt;
  const Forward2dResult r = project_forward2d(d, PathSide::Unknown, opt);
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_LT((r.points[0].p_world - at_angle(d, 35.0)).norm(), 1e-12);
  EXPECT_LT((r.points[1].p_world - at_angle(d, -35.0)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(r.points[0].weight, 0.5);
  EXPECT_DOUBLE_EQ(r.points[1].weight, 0.5);

  opt.unknown_side = UnknownSide::Skip;
  const Forward2dResult s = project_forward2d(d, PathSide::Unknown, opt);
  EXPECT_TRUE(s.points.empty());
  EXPECT_EQ(s.reject, ProjectionReject::AmbiguousSide);
}

TEST(Forward2d, TheFieldOfViewResolvesASplit) {
  // Boresight 50 deg left of the path, FOV 60: the right mirror point at -35 deg is 85 deg off.
  const Detection d = forward_detection(35.0, 50.0);
  ProjectionOptions opt;
  opt.fov_azimuth_deg = 60.0;
  const Forward2dResult r = project_forward2d(d, PathSide::Unknown, opt);
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_LT((r.points[0].p_world - at_angle(d, 35.0)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(r.points[0].weight, 1.0);
  // Both outside: a target at 150 deg.
  EXPECT_EQ(project_forward2d(forward_detection(150.0, 0.0), PathSide::Unknown, opt).reject,
            ProjectionReject::OutsideFov);
}

TEST(Forward2d, StraightAheadIsOnePoint) {
  const Detection d = forward_detection(0.0, 0.0);
  const Forward2dResult r = project_forward2d(d, PathSide::Unknown, ProjectionOptions{});
  ASSERT_EQ(r.points.size(), 1u);
  EXPECT_DOUBLE_EQ(r.points[0].weight, 1.0);
  EXPECT_LT((r.points[0].p_world - at_angle(d, 0.0)).norm(), 1e-12);
}

TEST(Forward2d, UncertainSmallAngleIsSpreadOverItsArcWithOneHit) {
  // 2 m ahead at alpha = 5 deg with sigma(v_D/v_R) = 0.01: cross-range error 2 * 0.01 / sin 5
  // deg = 0.23 m, far over the 5 cm gate. Rejected without spreading; spread over the arc of
  // alpha within 3 sigma (0 .. 15.2 deg) with spreading on.
  Detection d = forward_detection(5.0, 0.0);
  d.ratio_sigma = 0.01;
  ProjectionOptions opt;
  EXPECT_EQ(project_forward2d(d, PathSide::Left, opt).reject, ProjectionReject::Uncertain);
  opt.spread_max_arc_m = 1.0;
  const Forward2dResult r = project_forward2d(d, PathSide::Left, opt);
  EXPECT_TRUE(r.spread);
  ASSERT_GT(r.points.size(), 20u);
  double total = 0.0, best_w = 0.0;
  Vec3 best = Vec3::Zero();
  for (const WeightedPoint& p : r.points) {
    total += p.weight;
    EXPECT_NEAR((p.p_world - d.p_world_radar).norm(), d.range_m, 1e-9);  // on the range arc
    EXPECT_GE(p.p_world.y() - d.p_world_radar.y(), -1e-9);               // on the decided side
    if (p.weight > best_w) best_w = p.weight, best = p.p_world;
  }
  EXPECT_NEAR(total, 1.0, 1e-9);
  EXPECT_LT((best - at_angle(d, 5.0)).norm(), 0.02);  // heaviest where the ratio points
  // Undecided: both halves, the on-axis sample once.
  const Forward2dResult both = project_forward2d(d, PathSide::Unknown, opt);
  double left = 0.0, right = 0.0, axis = 0.0;
  for (const WeightedPoint& p : both.points) {
    const double y = p.p_world.y() - d.p_world_radar.y();
    (y > 1e-9 ? left : y < -1e-9 ? right : axis) += p.weight;
  }
  EXPECT_NEAR(left + right + axis, 1.0, 1e-9);
  EXPECT_NEAR(left, right, 1e-9);
  // An arc longer than spread_max_arc_m stays rejected.
  opt.spread_max_arc_m = 0.2;
  EXPECT_EQ(project_forward2d(d, PathSide::Left, opt).reject, ProjectionReject::Uncertain);
  // A fit clamped to the edge (v_D/v_R = 1, alpha = 0) spreads from the axis outwards.
  d.ratio = 1.0;
  opt.spread_max_arc_m = 1.0;
  const Forward2dResult edge = project_forward2d(d, PathSide::Left, opt);
  ASSERT_TRUE(edge.spread);
  EXPECT_LT((edge.points.front().p_world - at_angle(d, 0.0)).norm(), 1e-9);
}

}  // namespace
}  // namespace omni
