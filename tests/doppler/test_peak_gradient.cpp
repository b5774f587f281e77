// Peak-gradient estimate against an analytic pass of a point reflector.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "doppler/peak_gradient.hpp"

namespace omni {
namespace {

constexpr double kBin = 0.0214;

// A line at radar mileage s (radar at (s, 0)) holding Gaussian peaks at the given ranges.
RangeLine line_at(double s, const std::vector<double>& ranges_m, const std::vector<double>& heights) {
  RangeLine line;
  line.bin_m = kBin;
  line.mileage_m = s;
  line.p_world_radar = Vec3(s, 0.0, 0.2);
  line.stamp_s = s / 0.2;
  line.magnitude.assign(200, 0.01f);
  line.cross.assign(200, cfloat{});
  for (int k = 0; k < 200; ++k) {
    for (std::size_t i = 0; i < ranges_m.size(); ++i) {
      const double x = k - ranges_m[i] / kBin;
      line.magnitude[static_cast<std::size_t>(k)] += static_cast<float>(heights[i] * std::exp(-0.3 * x * x));
    }
  }
  return line;
}

double range_to(const Vec2& target, double s) {
  return (target - Vec2(s, 0.0)).norm();
}

TEST(PeakGradient, FollowsTheGeometricCurveOfAPass) {
  const Vec2 target(1.5, 0.8);  // closest approach 0.8 m at s = 1.5 m
  DopplerOptions opt;
  opt.subbin_correction = false;  // the test peaks are exact Gaussians
  PeakGradientEstimator est(opt, RadarParams{});
  int checked = 0;
  for (double s = 0.0; s <= 3.0 + 1e-9; s += 0.02) {
    for (const Detection& d : est.push(line_at(s, {range_to(target, s)}, {1.0}))) {
      const double s_mid = d.p_world_radar.x();
      const double expected = (target.x() - s_mid) / range_to(target, s_mid);  // cos(alpha)
      EXPECT_NEAR(d.ratio, expected, 0.01) << "s=" << s_mid;
      EXPECT_NEAR(d.range_m, range_to(target, s_mid), 0.002);
      EXPECT_NEAR(d.v_dir_world.x(), 1.0, 1e-9);
      ++checked;
    }
  }
  EXPECT_GE(checked, 140);
  EXPECT_EQ(est.stats().rejected_ratio, 0);
}

DopplerOptions three_point_window() {
  DopplerOptions opt;
  opt.subbin_correction = false;  // the test peaks are exact Gaussians
  opt.track_window_m = 0.04;      // 3 lines at 2 cm: a centred difference
  return opt;
}

TEST(PeakGradient, WindowIsOddAndAtLeastThree) {
  DopplerOptions opt;
  EXPECT_EQ(window_points(opt), 7);  // 0.10 m / 0.02 m -> 5 spacings -> 7 points, centred
  opt.track_window_m = 0.02;
  EXPECT_EQ(window_points(opt), 3);
  opt.track_window_m = 0.04;
  EXPECT_EQ(window_points(opt), 3);
}

TEST(PeakGradient, RejectsFasterThanTheRadar) {
  PeakGradientEstimator est(three_point_window(), RadarParams{});  // LocSearchArea 2 v_R admits the matches
  EXPECT_TRUE(est.push(line_at(0.00, {1.00}, {1.0})).empty());
  EXPECT_TRUE(est.push(line_at(0.02, {0.97}, {1.0})).empty());
  EXPECT_TRUE(est.push(line_at(0.04, {0.94}, {1.0})).empty());  // 3 cm closer per 2 cm: 1.5 v_R
  EXPECT_EQ(est.stats().rejected_ratio, 1);
}

TEST(PeakGradient, MatchesOneToOneNearestFirst) {
  PeakGradientEstimator est(three_point_window(), RadarParams{});
  est.push(line_at(0.00, {1.00, 2.00}, {1.0, 0.5}));
  est.push(line_at(0.02, {0.99, 2.01}, {1.0, 0.5}));
  const auto d = est.push(line_at(0.04, {0.98, 2.02}, {1.0, 0.5}));
  ASSERT_EQ(d.size(), 2u);
  EXPECT_NEAR(d[0].ratio, 0.5, 0.02);
  EXPECT_NEAR(d[0].p_world_radar.x(), 0.02, 1e-12);  // reported at the window centre
  EXPECT_NEAR(d[1].ratio, -0.5, 0.02);
  EXPECT_EQ(est.stats().tracks, 2);
}

TEST(PeakGradient, ShortTracksYieldNothing) {
  DopplerOptions opt;  // 7-point window
  opt.subbin_correction = false;
  PeakGradientEstimator est(opt, RadarParams{});
  long n = 0;
  for (int i = 0; i < 6; ++i) n += static_cast<long>(est.push(line_at(0.02 * i, {1.0 - 0.01 * i}, {1.0})).size());
  EXPECT_EQ(n, 0);
  n += static_cast<long>(est.push(line_at(0.12, {0.94}, {1.0})).size());
  EXPECT_EQ(n, 1);
}

TEST(PeakGradient, TrackSurvivesAShortGap) {
  PeakGradientEstimator est(three_point_window(), RadarParams{});
  est.push(line_at(0.00, {1.00}, {1.0}));
  est.push(line_at(0.02, {}, {}));  // peak missing in one line
  est.push(line_at(0.04, {0.98}, {1.0}));
  const auto d = est.push(line_at(0.06, {0.97}, {1.0}));
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NEAR(d[0].ratio, 0.5, 0.02);
  EXPECT_EQ(est.stats().tracks, 1);
}

TEST(PeakGradient, StandingStillKeepsTheTracks) {
  PeakGradientEstimator est(three_point_window(), RadarParams{});
  est.push(line_at(0.0, {1.0}, {1.0}));
  EXPECT_TRUE(est.push(line_at(0.0, {1.0}, {1.0})).empty());
  EXPECT_EQ(est.stats().skipped_still, 1);
  est.push(line_at(0.02, {0.99}, {1.0}));
  const auto d = est.push(line_at(0.04, {0.98}, {1.0}));
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NEAR(d[0].ratio, 0.5, 0.02);
}

TEST(PeakGradient, RatioJustAboveOneWithinTheFitsNoiseIsAlphaZeroNotMotion) {
  // A static reflector straight ahead: range falls by exactly 1 m per metre travelled; 1.5 mm
  // of range noise takes single fits above 1. They are the edge of the physical range (clamped
  // to 1), not motion: the track is never called dynamic and every fit is kept.
  DopplerOptions opt;
  opt.subbin_correction = false;
  opt.max_fit_rms_m = 0.0;
  PeakGradientEstimator est(opt, RadarParams{});
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.0015);
  long n = 0;
  for (int i = 0; i < 60; ++i) {
    const double s = 0.02 * i;
    for (const Detection& d : est.push(line_at(s, {3.0 - s + noise(rng)}, {1.0}))) {
      EXPECT_LE(d.ratio, 1.0);
      EXPECT_GT(d.ratio_sigma, 0.0);
      ++n;
    }
  }
  EXPECT_GT(est.stats().edge_ratio, 0);  // noise did take fits above 1
  EXPECT_EQ(est.stats().rejected_ratio, 0);
  EXPECT_EQ(est.stats().dynamic_tracks, 0);
  EXPECT_EQ(n, 60 - window_points(opt) + 1);
}

TEST(PeakGradient, RatioBeyondTheFitsNoiseMarksTheTrackDynamic) {
  DopplerOptions opt;
  opt.subbin_correction = false;
  PeakGradientEstimator est(opt, RadarParams{});
  long n = 0;
  for (int i = 0; i < 30; ++i) n += static_cast<long>(est.push(line_at(0.02 * i, {3.0 - 0.026 * i}, {1.0})).size());
  EXPECT_EQ(n, 0);  // 1.3 v_R: moving by itself
  EXPECT_EQ(est.stats().dynamic_tracks, 1);
  EXPECT_GT(est.stats().suppressed_dynamic + est.stats().rejected_ratio, 20);

  Detection d;
  d.ratio = 1.01;
  d.ratio_sigma = 0.005;
  EXPECT_FALSE(ratio_beyond_static(d, opt));  // within the 0.02 margin
  d.ratio = -1.05;
  EXPECT_TRUE(ratio_beyond_static(d, opt));
  d.ratio_sigma = 0.02;
  EXPECT_FALSE(ratio_beyond_static(d, opt));  // within 3 standard errors
  d.ratio = 1.04;
  d.ratio_sigma = 0.005;
  EXPECT_TRUE(ratio_beyond_static(d, opt));
  // ... but not beyond 3 standard errors of the fit and the odometry's walk over a 0.1 m window
  // (5 mm / sqrt(0.1 m) = 1.6 %).
  EXPECT_FALSE(ratio_beyond_static(d, opt, 0.1));
  opt.odometry_noise_per_sqrt_m = 0.0;
  EXPECT_TRUE(ratio_beyond_static(d, opt, 0.1));
}

// A pole 3.5 m ahead, 5 cm off the line of travel (v_D / v_R = cos(alpha) within 0.1 % of 1),
// passed with a wheel odometry whose mileage walks by 5 mm per sqrt(m) (the random layouts'
// drift): over one 0.1 m window that is 1.6 % of v_R, which takes fits of a static reflector
// beyond 1 by more than the fit's own residuals tell. With the odometry's noise in the dynamic
// test (the default, doppler.odometry_noise_per_sqrt_m) the pole is never called moving over 20
// seeds; with that noise left out (0) the same passes call it moving.
TEST(PeakGradient, AStaticReflectorAheadIsNotCalledMovingByTheOdometrysWalk) {
  const Vec2 pole(3.5, 0.05);
  auto dynamic_tracks = [&](double odometry_noise_per_sqrt_m) {
    long dynamic = 0, detections = 0;
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      DopplerOptions opt;
      opt.subbin_correction = false;
      opt.odometry_noise_per_sqrt_m = odometry_noise_per_sqrt_m;
      PeakGradientEstimator est(opt, RadarParams{});
      std::mt19937_64 rng(seed);
      std::normal_distribution<double> step(0.0, 0.005 * std::sqrt(0.02));
      double walk_m = 0.0;
      for (int i = 0; i < 120; ++i) {
        const double s = 0.02 * i;  // true travel
        if (i > 0) walk_m += step(rng);
        RangeLine line = line_at(s + walk_m, {range_to(pole, s)}, {1.0});
        detections += static_cast<long>(est.push(line).size());
      }
      dynamic += est.stats().dynamic_tracks;
    }
    return std::make_pair(dynamic, detections);
  };
  const auto [with_noise, mapped_with] = dynamic_tracks(0.005);
  const auto [without_noise, mapped_without] = dynamic_tracks(0.0);
  EXPECT_EQ(with_noise, 0);
  EXPECT_GT(mapped_with, 20 * 110);  // nearly every window of every pass (measured 2275 of 2300)
  EXPECT_GE(without_noise, 15);      // measured: 19 of 20
  EXPECT_LT(mapped_without, mapped_with);
}

TEST(PeakGradient, DetectionsCarryTheOdometrysPartOfTheirErrors) {
  // With the odometry's walk configured, each detection states what its fit cannot see: the
  // mileage's walk over the window (|ratio| sigma / sqrt(L)) and the direction's over its span.
  const Vec2 target(1.5, 0.8);
  for (const double noise : {0.0, 0.005}) {
    DopplerOptions opt;
    opt.subbin_correction = false;
    opt.odometry_noise_per_sqrt_m = noise;
    opt.travel_direction_m = 0.3;
    PeakGradientEstimator est(opt, RadarParams{});
    const double window_m = (window_points(opt) - 1) * opt.accumulation_distance_m;
    int checked = 0;
    for (double s = 0.0; s <= 1.0 + 1e-9; s += 0.02) {
      for (const Detection& d : est.push(line_at(s, {range_to(target, s)}, {1.0}))) {
        EXPECT_NEAR(d.odometry_ratio_sigma, std::abs(d.ratio) * noise / std::sqrt(window_m), 1e-9);
        EXPECT_NEAR(d.direction_sigma_rad, noise / std::sqrt(0.3), 1e-9);
        ++checked;
      }
    }
    EXPECT_GT(checked, 40);
  }
}

TEST(PeakGradient, RoughFitAlongATrackIsNotMapped) {
  // A track that jumps between two reflectors 1 cm apart (a crossing) is not a straight line
  // of range over mileage; the same ranges without the jump are.
  DopplerOptions opt;
  opt.subbin_correction = false;
  const std::vector<double> smooth = {1.000, 0.990, 0.980, 0.970, 0.960, 0.950, 0.940};
  const std::vector<double> jumpy = {1.000, 0.990, 0.980, 0.985, 0.975, 0.950, 0.940};
  for (const auto* ranges : {&smooth, &jumpy}) {
    PeakGradientEstimator est(opt, RadarParams{});
    std::size_t n = 0;
    for (std::size_t i = 0; i < ranges->size(); ++i)
      n += est.push(line_at(0.02 * static_cast<double>(i), {(*ranges)[i]}, {1.0})).size();
    EXPECT_EQ(n, ranges == &smooth ? 1u : 0u);
    EXPECT_EQ(est.stats().rejected_fit, ranges == &smooth ? 0 : 1);
  }
  opt.max_fit_rms_m = 0.0;  // off
  PeakGradientEstimator est(opt, RadarParams{});
  std::size_t n = 0;
  for (std::size_t i = 0; i < jumpy.size(); ++i)
    n += est.push(line_at(0.02 * static_cast<double>(i), {jumpy[i]}, {1.0})).size();
  EXPECT_EQ(n, 1u);
}

}  // namespace
}  // namespace omni
