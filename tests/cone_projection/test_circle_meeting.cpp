// Closest points of two 3D circles: the numeric search against brute force, and the parallel
// closed form against the numeric search.
#include <gtest/gtest.h>

#include <random>

#include "cone_projection/circle_meeting.hpp"

namespace omni {
namespace {

TEST(CircleMeeting, NumericClosestPointsAgreeWithBruteForce) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0), ur(0.2, 2.0);
  const int n = 1500;
  for (int trial = 0; trial < 15; ++trial) {
    const Circle3 a{Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng)).normalized(), ur(rng)};
    const Circle3 b{Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng)).normalized(), ur(rng)};
    std::vector<Vec3> pa(n), pb(n);
    for (int i = 0; i < n; ++i) {
      pa[static_cast<std::size_t>(i)] = circle_point(a, 2.0 * M_PI * i / n);
      pb[static_cast<std::size_t>(i)] = circle_point(b, 2.0 * M_PI * i / n);
    }
    double brute = 1e9;
    for (const Vec3& x : pa) {
      for (const Vec3& y : pb) brute = std::min(brute, (x - y).squaredNorm());
    }
    brute = std::sqrt(brute);
    const auto approaches = closest_approaches(a, b);
    ASSERT_FALSE(approaches.empty());
    const CircleApproach& best = approaches.front();
    EXPECT_LE(best.gap_m, brute + 1e-12);
    EXPECT_GE(best.gap_m, brute - (a.radius + b.radius) * M_PI / n);
    EXPECT_NEAR((best.on_a - best.on_b).norm(), best.gap_m, 1e-9);
    EXPECT_NEAR(point_circle_distance(best.on_a, a), 0.0, 1e-9);
    EXPECT_NEAR(point_circle_distance(best.on_b, b), 0.0, 1e-9);
  }
}

TEST(CircleMeeting, ParallelClosedFormAgreesWithNumeric) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), ur(0.2, 2.0);
  for (int trial = 0; trial < 40; ++trial) {
    const Vec3 n = Vec3(u(rng), u(rng), u(rng)).normalized();
    const Circle3 a{Vec3(u(rng), u(rng), u(rng)), n, ur(rng)};
    const Circle3 b{Vec3(u(rng), u(rng), u(rng)), trial % 2 ? n : Vec3(-n), ur(rng)};
    ASSERT_TRUE(parallel_circles(a, b));
    const CircleMeeting closed = meet_circles(a, b, 10.0);
    const auto numeric = closest_approaches(a, b);
    EXPECT_NEAR(closed.gap_m, numeric.front().gap_m, 1e-7) << "trial " << trial;
  }
}

}  // namespace
}  // namespace omni
