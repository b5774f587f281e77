// Binning of sweeps over radar travel, and the averaging functions.
#include <gtest/gtest.h>

#include <cmath>

#include "doppler/binning.hpp"

namespace omni {
namespace {

RangeProfile flat_profile(float value, int n = 50) {
  RangeProfile p;
  p.bin_m = 0.02;
  p.rx1_up.assign(static_cast<std::size_t>(n), cfloat(value, 0.0f));
  p.rx2_up = p.rx1_down = p.rx2_down = p.rx1_up;
  return p;
}

Iso3 pose_at_x(double x, double yaw = 0.0) {
  Iso3 T = Iso3::Identity();
  T.translation() = Vec3(x, 0.0, 0.2);
  T.linear() = Eigen::AngleAxisd(yaw, Vec3::UnitZ()).toRotationMatrix();
  return T;
}

TEST(Means, PythagoreanTrimmedMedian) {
  const std::vector<float> v = {1.0f, 2.0f, 4.0f, 8.0f};
  std::vector<float> s;
  EXPECT_NEAR(mean_of(MeanKind::Arithmetic, v, s), 3.75, 1e-9);
  EXPECT_NEAR(mean_of(MeanKind::Geometric, v, s), std::sqrt(8.0), 1e-6);
  EXPECT_NEAR(mean_of(MeanKind::Harmonic, v, s), 4.0 / (1 + 0.5 + 0.25 + 0.125), 1e-9);
  EXPECT_NEAR(mean_of(MeanKind::Trimmed50, v, s), 3.0, 1e-9);
  EXPECT_NEAR(mean_of(MeanKind::Median, v, s), 3.0, 1e-9);
  EXPECT_NEAR(mean_of(MeanKind::Median, {5.0f, 1.0f, 3.0f}, s), 3.0, 1e-9);
}

TEST(Means, ZeroDoesNotProduceNaN) {
  std::vector<float> s;
  const double h = mean_of(MeanKind::Harmonic, {0.0f, 1.0f}, s);
  EXPECT_TRUE(std::isfinite(h));
  EXPECT_GE(h, 0.0);
  EXPECT_TRUE(std::isfinite(mean_of(MeanKind::Geometric, {0.0f, 1.0f}, s)));
}

TEST(SweepBinner, ClosesBinsByTravelAndAveragesPose) {
  DopplerOptions opt;
  opt.accumulation_distance_m = 0.02;
  SweepBinner binner(opt);
  std::vector<RangeLine> lines;
  for (int i = 0; i <= 100; ++i) {  // 1 m in 1 cm steps
    auto line = binner.push(0.05 * i, pose_at_x(0.01 * i), flat_profile(static_cast<float>(1 + i % 2)));
    if (line) lines.push_back(*line);
  }
  ASSERT_EQ(lines.size(), 50u);  // the bin starting at 1.00 m is still open
  // First bin: sweeps at 0 and 1 cm; the sweep at 2 cm opens the next one.
  EXPECT_EQ(lines[0].n_sweeps, 2);
  EXPECT_NEAR(lines[0].mileage_m, 0.005, 1e-9);
  EXPECT_NEAR(lines[0].p_world_radar.x(), 0.005, 1e-9);
  EXPECT_NEAR(lines[0].stamp_s, 0.025, 1e-9);
  // Harmonic mean of 1 and 2.
  EXPECT_NEAR(lines[0].magnitude[0], 2.0 / (1 + 0.5), 1e-5);
  for (std::size_t i = 1; i < lines.size(); ++i) EXPECT_NEAR(lines[i].mileage_m - lines[i - 1].mileage_m, 0.02, 1e-9);
  for (std::size_t i = 1; i < lines.size(); ++i) EXPECT_GT(lines[i].mileage_m, lines[i - 1].mileage_m);
}

TEST(SweepBinner, StandingStillIsBoundedAndFlushEmitsRest) {
  DopplerOptions opt;
  SweepBinner binner(opt);
  int emitted = 0;
  for (int i = 0; i < SweepBinner::kMaxSweepsPerBin + 10; ++i)
    emitted += binner.push(0.01 * i, pose_at_x(0.0, 0.001 * i), flat_profile(1.0f, 4)) ? 1 : 0;
  EXPECT_EQ(emitted, 1);
  const auto rest = binner.flush();
  ASSERT_TRUE(rest);
  EXPECT_EQ(rest->n_sweeps, 10);
  EXPECT_FALSE(binner.flush());
}

}  // namespace
}  // namespace omni
