// locate_reflector: a radar on a lever arm turning on the spot trilaterates a reflector from its
// ranges alone; without a lever arm it keeps the strongest line of sight.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "doppler/reflector_fit.hpp"

namespace omni {
namespace {

// A turn of the body about `centre` with the radar `lever_m` out along its boresight; the
// reflector's echo falls off away from the boresight (main lobe about +-40 deg).
std::vector<ReflectorSighting> turn(const Vec2& centre, double lever_m, const Vec2& reflector, double noise_m,
                                    unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_m);
  std::vector<ReflectorSighting> out;
  for (int i = 0; i < 360; ++i) {
    const double heading = i * M_PI / 180.0;
    const Vec2 dir(std::cos(heading), std::sin(heading));
    const Vec2 p = centre + lever_m * dir;
    const Vec2 d = reflector - p;
    const double off = std::remainder(std::atan2(d.y(), d.x()) - heading, 2.0 * M_PI);
    const double gain = std::exp(-0.5 * std::pow(off / 0.5, 2.0));
    out.push_back({p, heading, d.norm() + noise(rng), gain});
  }
  return out;
}

class ReflectorFit : public ::testing::TestWithParam<double> {};

TEST_P(ReflectorFit, LeverArmTrilaterates) {
  const Vec2 centre(0.3, -0.2), reflector(1.5, 0.7);
  const Vec2 found = locate_reflector(turn(centre, GetParam(), reflector, 0.0, 1));
  EXPECT_NEAR((found - reflector).norm(), 0.0, 1e-6);
  // With range noise of a fifth of a range bin (4 mm) the fit stays within a centimetre.
  const Vec2 noisy = locate_reflector(turn(centre, GetParam(), reflector, 0.004, 2));
  EXPECT_LT((noisy - reflector).norm(), 0.01);
}

// (With a 0.1 m arm at 1.6 m the positions of the main lobe span too little to pin the
// cross-range direction, and the fit keeps the line of sight, as documented.)
INSTANTIATE_TEST_SUITE_P(LeverArms, ReflectorFit, ::testing::Values(0.2, 0.3, 0.5));

TEST(ReflectorFitAxis, WithoutLeverArmKeepsTheStrongestLineOfSight) {
  const Vec2 centre(0.0, 0.0), reflector(0.0, 2.0);
  const auto sightings = turn(centre, 0.0, reflector, 0.0, 3);
  const Vec2 found = locate_reflector(sightings);
  // All positions coincide: the range fixes only the distance, the strongest sweep the bearing.
  EXPECT_NEAR(found.norm(), 2.0, 1e-9);
  EXPECT_NEAR(std::atan2(found.y(), found.x()), M_PI / 2.0, M_PI / 180.0);
}

TEST(ReflectorFitAxis, SidelobesDoNotPullTheFit) {
  const Vec2 centre(0.0, 0.0), reflector(1.0, 1.0);
  auto sightings = turn(centre, 0.2, reflector, 0.0, 4);
  // Weak sightings (below half the strongest) with wrong ranges are left out of the fit.
  for (auto& s : sightings)
    if (s.peak < 0.3) s.range_m += 0.5;
  EXPECT_NEAR((locate_reflector(sightings) - reflector).norm(), 0.0, 1e-6);
}

TEST(ReflectorFitAxis, NoSightingsIsAnError) {
  EXPECT_THROW(locate_reflector({}), std::invalid_argument);
}

}  // namespace
}  // namespace omni
