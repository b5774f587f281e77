// Direct FMCW Doppler: rising and falling peaks paired, f_D = (f_down - f_up) / 2 (eq. 2.18).
#include <gtest/gtest.h>

#include "doppler/fmcw_doppler.hpp"
#include "sim/profile_render.hpp"
#include "support/raw_chain_helpers.hpp"

namespace omni {
namespace {

Peak peak_at(double range_m, double height = 1.0) {
  Peak p;
  p.range_m = range_m;
  p.height = height;
  return p;
}

TEST(FmcwDoppler, PairedPeaksGiveRangeAndSpeed) {
  const FmcwDopplerParams params = FmcwDopplerParams::from(RadarParams{}, 3.0);
  // 400 Hz per m/s at 60 GHz; at 5 ms sweeps that is one 2.14 cm bin per m/s and half.
  EXPECT_NEAR(params.shift_m(1.0), RadarParams{}.range_resolution_m(), 1e-4);
  for (double v : {-2.0, -0.5, 0.0, 1.2, 2.5}) {
    const double s = params.shift_m(v);
    const auto targets = pair_fmcw_peaks({peak_at(1.0 - s)}, {peak_at(1.0 + s)}, params, 0.01);
    ASSERT_EQ(targets.size(), 1u) << v;
    EXPECT_NEAR(targets[0].range_m, 1.0, 1e-12);
    EXPECT_NEAR(targets[0].doppler_hz, 2.0 * v / params.wavelength_m, 1e-6);
    EXPECT_NEAR(targets[0].closing_speed_mps, v, 1e-9);
  }
}

TEST(FmcwDoppler, PairsAreMutuallyNearestAndWithinTheSpeedWindow) {
  const FmcwDopplerParams params = FmcwDopplerParams::from(RadarParams{}, 1.0);
  const double s = params.shift_m(0.5);
  // Two targets, and a lone falling peak far from any rising one.
  const auto targets = pair_fmcw_peaks({peak_at(0.8 - s), peak_at(2.0 + s)},
                                       {peak_at(0.8 + s), peak_at(2.0 - s), peak_at(3.0)}, params, 0.005);
  ASSERT_EQ(targets.size(), 2u);
  EXPECT_NEAR(targets[0].closing_speed_mps, 0.5, 1e-9);
  EXPECT_NEAR(targets[1].closing_speed_mps, -0.5, 1e-9);
  // A split beyond 2 shift(max speed) + tolerance does not pair.
  EXPECT_TRUE(pair_fmcw_peaks({peak_at(1.0)}, {peak_at(1.0 + 2.0 * params.shift_m(1.2))}, params, 0.005).empty());
}

TEST(FmcwDoppler, FastSensorResolvesSpeedFromOneProfile) {
  // A 50 ms sweep: 40 Hz (0.1 m/s) per bin, so 0.8 m/s splits the halves by 16 bins.
  RadarParams radar;
  radar.t_sweep_s = 0.05;
  SimOptions sim;
  Echo e = testing_raw::echo_at(1.5, 0.2, 10.0, 0.8);
  RangeProfile profile = render_clean_profile({e}, radar, sim);
  std::mt19937_64 rng(3);
  add_noise(profile, sim.noise_v, rng);
  const auto targets = direct_fmcw_doppler(profile, FmcwDopplerParams::from(radar, 2.0), DopplerOptions{});
  ASSERT_EQ(targets.size(), 1u);
  EXPECT_NEAR(targets[0].range_m, 1.5, 0.005);
  EXPECT_NEAR(targets[0].closing_speed_mps, 0.8, 0.01);
}

TEST(FmcwDoppler, WorksOnTheRawChainAtTheRic60aRate) {
  // 5 ms: 3 m/s closing is 3 bins of split, resolved through bits -> profile (fast path).
  const RadarParams radar;
  SimOptions sim;
  sim.body_echo_v = 0.0;
  const RadarEcho echo = testing_raw::render({testing_raw::echo_at(2.0, 0.1, 0.0, 3.0)}, radar, sim);
  const RangeProfile profile = testing_raw::transform(echo, radar, RangeFftMode::Fast);
  const auto targets = direct_fmcw_doppler(profile, FmcwDopplerParams::from(radar, 5.0), DopplerOptions{});
  ASSERT_EQ(targets.size(), 1u);
  EXPECT_NEAR(targets[0].range_m, 2.0, 0.005);
  EXPECT_NEAR(targets[0].closing_speed_mps, 3.0, 0.1);
}

}  // namespace
}  // namespace omni
