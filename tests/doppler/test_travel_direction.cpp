// The travel direction (doppler/travel_direction.hpp): a jittering straight path and a steady arc.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "doppler/travel_direction.hpp"

namespace omni {
namespace {

// RMS error (deg) of the direction of a straight path along +x whose positions walk sideways by
// 5 mm/sqrt(m) (the random layouts' odometry), averaged over `span_m`, 20 seeds of 4 m.
double direction_rms_deg(double span_m) {
  double sse = 0.0;
  long n = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> step(0.0, 0.005 * std::sqrt(0.02));
    TravelDirection travel(span_m);
    double y = 0.0;
    for (int i = 0; i <= 200; ++i) {
      const double s = 0.02 * i;
      if (i > 0) y += step(rng);
      travel.push(s, Vec3(s, y, 0.0), Eigen::Quaterniond::Identity());
      if (s < span_m) continue;
      const auto v = travel.direction(s - 0.1, Eigen::Quaterniond::Identity());
      EXPECT_TRUE(v);
      if (!v) return 1e9;
      const double e = std::atan2(v->y(), v->x()) * 180.0 / M_PI;
      sse += e * e;
      ++n;
    }
  }
  return std::sqrt(sse / static_cast<double>(n));
}

TEST(TravelDirection, AveragesTheOdometrysSidewaysWalk) {
  // sigma / sqrt(L): 0.91 deg over 0.1 m, 0.52 deg over 0.3 m.
  const double window = direction_rms_deg(0.1), span = direction_rms_deg(0.3);
  std::printf("direction of travel RMS error: %.3f deg over 0.1 m, %.3f deg over 0.3 m\n", window, span);
  EXPECT_NEAR(window, 0.91, 0.15);
  EXPECT_NEAR(span, 0.52, 0.1);
  EXPECT_LT(span, 0.7 * window);
}

TEST(TravelDirection, ASteadyArcKeepsItsTangentInTheRadarsFrame) {
  // A radar on a circle of radius 1 m, looking along its tangent: after 0.3 m of arc (17 deg of
  // turn) the direction is still the tangent at the newest pose, not the chord's.
  TravelDirection travel(0.3);
  std::optional<Vec3> v;
  for (int i = 0; i <= 30; ++i) {
    const double phi = 0.02 * i;  // arc length = angle (R = 1 m)
    const Eigen::Quaterniond q(Eigen::AngleAxisd(phi + M_PI / 2.0, Vec3::UnitZ()));
    travel.push(phi, Vec3(std::cos(phi), std::sin(phi), 0.0), q);
    if (i == 30) v = travel.direction(phi - 0.1, q);
  }
  ASSERT_TRUE(v);
  const Vec3 tangent(-std::sin(0.6), std::cos(0.6), 0.0);
  EXPECT_GT(v->dot(tangent), std::cos(0.2 * M_PI / 180.0));
}

}  // namespace
}  // namespace omni
