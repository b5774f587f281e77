// Sample splitting: weights sum to one and reproduce the point (bilinear), property style.
#include <gtest/gtest.h>

#include <random>

#include "cone_projection/sample_split.hpp"

namespace omni {
namespace {

class SampleSplit : public ::testing::TestWithParam<double> {};

TEST_P(SampleSplit, WeightsSumToOneAndCentroidIsThePoint) {
  const double res = GetParam();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-5.0, 5.0);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 p(u(rng), u(rng), 0.2);
    const auto split = split_sample_xy(p, res);
    double sum = 0.0;
    Vec3 centroid = Vec3::Zero();
    for (const auto& wp : split) {
      EXPECT_GE(wp.weight, 0.0);
      EXPECT_LE(wp.weight, 1.0);
      EXPECT_LE((wp.p_world - p).head<2>().cwiseAbs().maxCoeff(), res + 1e-12);
      EXPECT_DOUBLE_EQ(wp.p_world.z(), p.z());
      sum += wp.weight;
      centroid += wp.weight * wp.p_world;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    EXPECT_NEAR((centroid - p).norm(), 0.0, 1e-9);
  }
}

TEST_P(SampleSplit, PointOnAVoxelCentreGetsAllTheWeight) {
  const double res = GetParam();
  const Vec3 centre(3.5 * res, -1.5 * res, 0.0);
  double max_w = 0.0;
  for (const auto& wp : split_sample_xy(centre, res)) {
    if (wp.weight > max_w) max_w = wp.weight;
    if (wp.weight > 0.5) {
      EXPECT_NEAR((wp.p_world - centre).norm(), 0.0, 1e-9);
    }
  }
  EXPECT_NEAR(max_w, 1.0, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Resolutions, SampleSplit, ::testing::Values(0.01, 0.025, 0.05, 0.1));

}  // namespace
}  // namespace omni
