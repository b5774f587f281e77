// The raw-level simulator: packed words that decode to the scene's tones at the profile level's
// amplitudes and noise per bin, deterministically, and the SimSource running the whole chain.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "radar_io/signal/echo_decoder.hpp"
#include "sim/profile_render.hpp"
#include "sim/scene.hpp"
#include "sim/source.hpp"
#include "support/raw_chain_helpers.hpp"

namespace omni {
namespace {

using namespace testing_raw;

TEST(RawSim, MessageFollowsTheContractLayout) {
  const RadarParams params;
  const RadarEcho echo = render({}, params, SimOptions{});
  EXPECT_EQ(echo.n_sweeps, 1);
  EXPECT_DOUBLE_EQ(echo.t_sweep_s, params.t_sweep_s);
  EXPECT_EQ(echo.packed_echo.size(), 125000u / 8);
  const EchoCheck check = check_echo(echo, params.sample_rate_hz);
  ASSERT_TRUE(check.layout) << check.detail;
  // With nothing but the crosstalk DC (1.2 V mid-scale), every channel averages 1.2 V.
  SweepSamples s;
  decode_sweep(echo, *check.layout, 0, s);
  const cfloat mean1 = std::accumulate(s.rx1.begin(), s.rx1.end(), cfloat(0, 0)) / static_cast<float>(s.rx1.size());
  const cfloat mean2 = std::accumulate(s.rx2.begin(), s.rx2.end(), cfloat(0, 0)) / static_cast<float>(s.rx2.size());
  for (float m : {mean1.real(), mean1.imag(), mean2.real(), mean2.imag()}) EXPECT_NEAR(m, 1.2f, 0.01f);
}

TEST(RawSim, NoisePerBinMatchesTheProfileLevel) {
  // Thermal noise is scaled so that a Blackman-windowed bin holds E|n|^2 = noise_v^2; the
  // sigma-delta's shaped quantisation noise adds little inside the beat band.
  const RadarParams params;
  SimOptions sim;
  sim.body_echo_v = 0.0;
  double power = 0.0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const RangeProfile p = transform(render({}, params, sim, seed), params, RangeFftMode::Full);
    for (int k = 20; k < p.size(); ++k)
      for (const auto* v : {&p.rx1_up, &p.rx2_up, &p.rx1_down, &p.rx2_down}) {
        power += std::norm((*v)[static_cast<std::size_t>(k)]);
        ++n;
      }
  }
  const double rms = std::sqrt(power / n);
  EXPECT_NEAR(rms / sim.noise_v, 1.0, 0.15) << rms;
  // No thermal noise: quantisation alone stays >= 20 dB below the profile level's noise_v.
  sim.noise_v = 0.0;
  const RangeProfile q = transform(render({}, params, sim), params, RangeFftMode::Full);
  double qpower = 0.0;
  for (int k = 20; k < q.size(); ++k) qpower += std::norm(q.rx1_up[static_cast<std::size_t>(k)]);
  EXPECT_LT(std::sqrt(qpower / (q.size() - 20)), 0.1 * SimOptions{}.noise_v);
}

TEST(RawSim, EchoesMatchTheProfileLevelAmplitudeAndPhase) {
  const RadarParams params;
  SimOptions sim;
  sim.noise_v = 0.0;
  const std::vector<Echo> echoes = {echo_at(1.0, 0.08, 30.0, 0.15), echo_at(2.2, 0.12, -40.0)};
  const RangeProfile raw = transform(render(echoes, params, sim), params, RangeFftMode::Full);
  const RangeProfile clean = render_clean_profile(echoes, params, sim);
  for (double range : {1.0, 2.2}) {
    const int k = static_cast<int>(std::lround(range / params.range_resolution_m()));
    for (auto member :
         {&RangeProfile::rx1_up, &RangeProfile::rx2_up, &RangeProfile::rx1_down, &RangeProfile::rx2_down}) {
      const cfloat a = (raw.*member)[static_cast<std::size_t>(k)], b = (clean.*member)[static_cast<std::size_t>(k)];
      EXPECT_NEAR(std::abs(a - b), 0.0, 0.02 * std::abs(b)) << range << " m: " << a << " vs " << b;
    }
  }
}

TEST(RawSim, SameSeedSameWordsOtherSeedOtherWords) {
  const RadarParams params;
  const std::vector<Echo> echoes = {echo_at(1.3, 0.05)};
  const RadarEcho a = render(echoes, params, SimOptions{}, 5), b = render(echoes, params, SimOptions{}, 5);
  const RadarEcho c = render(echoes, params, SimOptions{}, 6);
  EXPECT_EQ(a.packed_echo, b.packed_echo);
  EXPECT_NE(a.packed_echo, c.packed_echo);
}

TEST(RawSim, OverloadIsClippedCountedAndNeverNaN) {
  const RadarParams params;
  RawEchoRenderer renderer(params, SimOptions{});
  std::mt19937_64 rng(1);
  RadarEcho echo;
  renderer.render({echo_at(0.5, 4.0)}, 0.0, rng, echo);
  EXPECT_GT(renderer.counts().clipped, 0);
  // The modulator recovers: the next, quiet sweep decodes to a clean noise floor.
  renderer.render({echo_at(1.0, 0.05)}, 0.01, rng, echo);
  for (RangeFftMode mode : {RangeFftMode::Fast, RangeFftMode::Full}) {
    const RangeProfile p = transform(echo, params, mode);
    for (const cfloat& v : p.rx1_up) ASSERT_TRUE(std::isfinite(v.real()) && std::isfinite(v.imag()));
    const auto pk = peak_near(p.rx1_up, p.rx2_up, 1.0 / params.range_resolution_m());
    ASSERT_TRUE(pk);
    EXPECT_NEAR(pk->height, 0.05, 0.01);
  }
}

TEST(RawSim, RejectsCrosstalkOutsideTheFullScale) {
  SimOptions sim;
  sim.raw_crosstalk_v = 4.0;
  EXPECT_THROW(RawEchoRenderer(RadarParams{}, sim), std::invalid_argument);
}

Scene small_scene() {
  return parse_scene_text(
      "objects:\n"
      "  - {type: cylinder, name: can, x: 0.5, y: 0.8, radius_m: 0.033, z_max_m: 0.6, material: metal}\n"
      "trajectory:\n"
      "  segments:\n"
      "    - {type: straight, length_m: 0.05, speed_mps: 0.2}\n",
      "raw test scene");
}

TEST(RawSim, SimSourceRunsTheWholeChainAtTheRawLevel) {
  RadarParams params;
  RadarMount mount;
  mount.yaw_deg = 90.0;
  mount.z = 0.2;
  SimOptions sim;
  sim.level = SimLevel::Raw;
  for (RangeFftMode mode : {RangeFftMode::Fast, RangeFftMode::Full}) {
    SimSource a(small_scene(), params, mount, sim, RangeFftOptions{mode});
    SimSource b(small_scene(), params, mount, sim, RangeFftOptions{mode});
    int frames = 0;
    while (auto fa = a.next()) {
      const auto fb = b.next();
      ASSERT_TRUE(fb);
      EXPECT_EQ(fa->profile.size(), params.n_range_bins());
      EXPECT_EQ(fa->profile.rx1_up, fb->profile.rx1_up);
      ++frames;
      // The can at ~0.8 m (beside the path) shows as a peak well above noise_v.
      const auto pk = peak_near(fa->profile.rx1_up, fa->profile.rx2_up,
                                (std::hypot(0.5 - fa->stamp_s * 0.2, 0.8) - 0.033) / params.range_resolution_m());
      ASSERT_TRUE(pk);
      EXPECT_GT(pk->height, 10.0 * sim.noise_v);
    }
    EXPECT_EQ(frames, a.sweep_count());
  }
}

}  // namespace
}  // namespace omni
