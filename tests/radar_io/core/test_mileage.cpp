// The radar's mileage over chords (radar_io/core/mileage.hpp) against summed steps of a jittery
// odometry, and on a turn.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "radar_io/core/mileage.hpp"

namespace omni {
namespace {

Iso3 at(double x_m, double y_m) {
  Iso3 T = Iso3::Identity();
  T.translation() = Vec3(x_m, y_m, 0.2);
  return T;
}

// 2 m straight at 1 mm per 5 ms step (0.2 m/s) with the random layouts' odometry noise: every
// step's x and y get errors of 5 mm sqrt(1 mm) = 0.16 mm, a random walk of 5 mm per sqrt(m).
// Summed steps overstate the path by s^2 / (2 step) per step, 1.25 %; chords of 2 cm leave
// 0.06 % of it, under the walk's own 5 mm sqrt(2 m) = 7 mm (0.35 %) at the end.
TEST(RadarMileage, ChordsDoNotSumTheOdometrysJitter) {
  constexpr int kSteps = 2000;
  constexpr double kStep_m = 0.001;
  double steps_overstated = 0.0, chords_error = 0.0;
  constexpr int kSeeds = 10;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> jitter(0.0, 0.005 * std::sqrt(kStep_m));
    RadarMileage steps, chords(0.02);
    double x = 0.0, y = 0.0, last = 0.0;
    for (int i = 0; i <= kSteps; ++i) {
      if (i > 0) {
        x += kStep_m + jitter(rng);
        y += jitter(rng);
      }
      steps.add(at(x, y));
      chords.add(at(x, y));
      EXPECT_GE(chords.mileage_m(), last);  // never decreases
      last = chords.mileage_m();
    }
    const double path_m = std::hypot(x, y);  // the odometry's own end point, walk included
    steps_overstated += steps.mileage_m() / path_m - 1.0;
    chords_error += std::abs(chords.mileage_m() / path_m - 1.0);
  }
  EXPECT_GT(steps_overstated / kSeeds, 0.010);
  EXPECT_LT(chords_error / kSeeds, 0.002);
}

// A quarter circle of radius 0.5 m in 1 mm steps: summed steps follow the arc to 1e-6; 2 cm
// chords understate it by c^2 / (24 R^2) = 0.007 %.
TEST(RadarMileage, ChordsFollowATurn) {
  constexpr double kR = 0.5;
  const int n = static_cast<int>(std::round(kR * M_PI / 2.0 / 0.001));
  RadarMileage steps, chords(0.02);
  for (int i = 0; i <= n; ++i) {
    const double phi = M_PI / 2.0 * i / n;
    steps.add(at(kR * std::cos(phi), kR * std::sin(phi)));
    chords.add(at(kR * std::cos(phi), kR * std::sin(phi)));
  }
  const double arc_m = kR * M_PI / 2.0;
  EXPECT_NEAR(steps.mileage_m(), arc_m, 1e-6);
  EXPECT_LT(chords.mileage_m(), arc_m);
  EXPECT_GT(chords.mileage_m(), arc_m * (1.0 - 2e-4));
}

// Standing still with jitter: no mileage beyond the jitter's own size.
TEST(RadarMileage, StandingStillAddsNoPath) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> jitter(0.0, 1e-4);
  RadarMileage chords(0.02), steps;
  for (int i = 0; i < 10000; ++i) {
    chords.add(at(jitter(rng), jitter(rng)));
    steps.add(at(jitter(rng), jitter(rng)));
  }
  EXPECT_LT(chords.mileage_m(), 1e-3);
  EXPECT_GT(steps.mileage_m(), 1.0);  // 10^4 steps of ~0.18 mm
}

}  // namespace
}  // namespace omni
