// PassAlignment (cone_projection/pass_alignment.hpp): the odometry's drift between passes told
// by re-observed landmarks.
#include <gtest/gtest.h>

#include <cmath>

#include "cone_projection/pass_alignment.hpp"

namespace omni {
namespace {

const Eigen::Matrix2d kFitCov = Eigen::Matrix2d::Identity() * 1e-6;  // a 1 mm fit

// Fits trusted to their own 1 mm (floored at 2 mm): the filter's arithmetic alone. The shipped
// floor (1 cm) weighs each match against the model's own error beyond a fit's covariance.
PassAlignmentOptions exact_fits() {
  PassAlignmentOptions o;
  o.fit_sigma_floor_m = 0.002;
  return o;
}

// Drives the body along x from `from` to `to` (odometry frame) in 1 cm steps.
void drive(PassAlignment& a, double from, double to) {
  for (double x = from; x <= to + 1e-9; x += 0.01) a.advance(Vec2(x, 0.0));
}

// Pass 1 makes landmarks at the reflectors; after 6 m of travel the odometry's frame has moved
// by (3, -2) cm: pass 2 fits the same reflectors there. Its first match pulls the map back most
// of the way, the second nearly all of it, and a point mapped then lands within 5 mm of where
// pass 1 put it.
TEST(PassAlignment, ReobservedLandmarksTellTheDrift) {
  PassAlignment a{exact_fits()};
  drive(a, 0.0, 1.0);
  const Vec2 can(0.5, 1.5), pole(1.5, -1.2);
  EXPECT_FALSE(a.observe({1, 1}, can, kFitCov, true));
  EXPECT_FALSE(a.observe({2, 2}, pole, kFitCov, true));
  EXPECT_EQ(a.landmarks(), 2);
  drive(a, 1.01, 6.0);
  const Vec2 drift(0.03, -0.02);
  EXPECT_TRUE(a.observe({3, 3}, can + drift, kFitCov, false));
  const double after_one = (a.to_map(Vec3(0.5, 1.5, 0.0) + Vec3(drift.x(), drift.y(), 0.0)).head<2>() - can).norm();
  EXPECT_LT(after_one, 0.5 * drift.norm());
  EXPECT_TRUE(a.observe({4, 4}, pole + drift, kFitCov, false));
  const Vec3 p = a.to_map(Vec3(1.0 + drift.x(), 0.5 + drift.y(), 0.3));
  EXPECT_NEAR(p.x(), 1.0, 0.005);
  EXPECT_NEAR(p.y(), 0.5, 0.005);
  EXPECT_DOUBLE_EQ(p.z(), 0.3);  // the odometry drifts in x, y and yaw only
  EXPECT_EQ(a.matches(), 2);
  EXPECT_EQ(a.landmarks(), 2);
  // A key matches once.
  EXPECT_FALSE(a.observe({3, 3}, can + drift, kFitCov, false));
}

// The odometry's heading has turned 0.5 deg about the body at (6, 0): landmarks 1.5 m either
// side of the path come back rotated about it, and two of them tell the yaw.
TEST(PassAlignment, TwoLandmarksTellTheYaw) {
  PassAlignment a{exact_fits()};
  drive(a, 0.0, 2.0);
  const Vec2 left(1.0, 1.5), right(2.0, -1.5);
  a.observe({1, 1}, left, kFitCov, true);
  a.observe({2, 2}, right, kFitCov, true);
  drive(a, 2.01, 6.0);
  const double yaw = 0.5 * M_PI / 180.0;
  const Eigen::Rotation2Dd turn(-yaw);  // odometry = R(-yaw) (map - body) + body
  const Vec2 body(6.0, 0.0);
  EXPECT_TRUE(a.observe({3, 3}, body + turn * (left - body), kFitCov, false));
  EXPECT_TRUE(a.observe({4, 4}, body + turn * (right - body), kFitCov, false));
  EXPECT_NEAR(a.yaw_rad(), yaw, 0.15 * M_PI / 180.0);
}

// A final fit 15 cm from a landmark (within twice the 10 cm gate) becomes none; one 1.5 m away
// does. Live fits: one 9 cm from a landmark and 16 cm from the next matches neither (ambiguous),
// one 30 cm off is beyond the gate, and one known to 4 cm only is ignored.
TEST(PassAlignment, FarAmbiguousAndUncertainFitsDoNotMatch) {
  PassAlignment a{PassAlignmentOptions{}};
  drive(a, 0.0, 1.0);
  a.observe({1, 1}, Vec2(0.5, 1.0), kFitCov, true);
  a.observe({2, 2}, Vec2(0.65, 1.0), kFitCov, true);
  EXPECT_EQ(a.landmarks(), 1);  // the second is beside the first (within twice the gate): no landmark
  a.observe({3, 3}, Vec2(2.0, 1.0), kFitCov, true);
  EXPECT_EQ(a.landmarks(), 2);
  PassAlignment b{PassAlignmentOptions{}};
  drive(b, 0.0, 1.0);
  b.observe({1, 1}, Vec2(0.5, 1.0), kFitCov, true);
  b.observe({2, 2}, Vec2(0.5, 1.25), kFitCov, true);
  EXPECT_EQ(b.landmarks(), 2);
  drive(b, 1.01, 4.0);
  EXPECT_FALSE(b.observe({3, 3}, Vec2(0.5, 1.09), kFitCov, false));  // 9 and 16 cm: ambiguous
  EXPECT_FALSE(b.observe({4, 4}, Vec2(0.8, 1.0), kFitCov, false));   // 30 cm off: beyond the gate
  EXPECT_FALSE(b.observe({5, 5}, Vec2(0.51, 1.0), Eigen::Matrix2d::Identity() * 16e-4, false));
  EXPECT_EQ(b.matches(), 0);
  EXPECT_NEAR(b.to_map(Vec3(3.0, 0.0, 0.0)).x(), 3.0, 1e-12);  // no correction
}

// A long patrol: landmarks beyond the bound forget the oldest first; the rest keep their places
// and still match.
TEST(PassAlignment, KeepsAtMostItsBoundOfLandmarks) {
  PassAlignment a{exact_fits()};
  drive(a, 0.0, 1.0);
  const long n = PassAlignment::kMaxLandmarks + 44;
  for (long i = 0; i < n; ++i) a.observe({i, i}, Vec2(0.5 * static_cast<double>(i), 2.0), kFitCov, true);
  EXPECT_EQ(a.landmarks(), PassAlignment::kMaxLandmarks);
  EXPECT_NEAR(a.landmark(0).x(), 0.5 * 44, 1e-9);  // the first 44 forgotten
  EXPECT_NEAR(a.landmark(PassAlignment::kMaxLandmarks - 1).x(), 0.5 * static_cast<double>(n - 1), 1e-9);
  EXPECT_FALSE(a.observe({n, n}, Vec2(0.5 * 10, 2.0), kFitCov, false));  // forgotten: no match
  EXPECT_TRUE(a.observe({n + 1, n + 1}, Vec2(0.5 * 100 + 0.002, 2.0), kFitCov, false));
}

}  // namespace
}  // namespace omni
