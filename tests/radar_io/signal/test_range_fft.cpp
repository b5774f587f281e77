// Range transforms: the reference against the RangeProfile convention, tones, resolution and
// DOA through the whole raw chain (bits -> profile), and fast-vs-reference agreement.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "radar_io/core/range_axis.hpp"
#include "radar_io/signal/range_fft_fast.hpp"
#include "radar_io/signal/range_fft_full.hpp"
#include "sim/profile_render.hpp"
#include "support/raw_chain_helpers.hpp"

namespace omni {
namespace {

using namespace testing_raw;

SimOptions quiet_sim(double noise_v = 0.002) {
  SimOptions sim;
  sim.noise_v = noise_v;
  return sim;
}

TEST(RangeFftFull, ToneReadsAsTheProfileConventionInBothHalves) {
  // A tone of complex amplitude A, phase referred to the half's centre, at fractional bin k0
  // must read A * blackman_kernel(k - k0) (real kernel: the convention of sim/profile_render.hpp).
  const long n = 4000;
  const int bins = 120;
  const double k0 = 37.3;
  const std::complex<double> a = std::polar(0.5, 0.7);
  SweepSamples s;
  s.samples_per_half = n;
  s.rx1.resize(2 * n);
  s.rx2.resize(2 * n);
  const double c = 0.5 * (n - 1);
  for (long i = 0; i < n; ++i) {
    const double ph = 2.0 * M_PI * k0 * (static_cast<double>(i) - c) / n;
    const std::complex<double> up = a * std::polar(1.0, ph), down = a * std::polar(1.0, -ph);
    s.rx1[static_cast<std::size_t>(i)] = cfloat(static_cast<float>(up.real()), static_cast<float>(up.imag()));
    s.rx1[static_cast<std::size_t>(n + i)] = cfloat(static_cast<float>(down.real()), static_cast<float>(down.imag()));
  }
  s.rx2 = s.rx1;
  FullRangeFft fft(n, bins);
  RangeProfile p;
  fft.transform(s, p);
  ASSERT_EQ(p.size(), bins);
  for (int k = 20; k < 55; ++k) {
    const std::complex<double> expected = a * blackman_kernel(k - k0);
    EXPECT_NEAR(std::abs(std::complex<double>(p.rx1_up[static_cast<std::size_t>(k)]) - expected), 0.0, 2e-4) << k;
    EXPECT_NEAR(std::abs(std::complex<double>(p.rx1_down[static_cast<std::size_t>(k)]) - expected), 0.0, 2e-4) << k;
  }
}

TEST(RangeFft, RangeAxisOfTheDefaultSweep) {
  const RadarParams params;
  const RadarEcho echo = render({}, params, quiet_sim());
  for (RangeFftMode mode : {RangeFftMode::Fast, RangeFftMode::Full}) {
    const RangeProfile p = transform(echo, params, mode);
    EXPECT_NEAR(p.bin_m, params.range_resolution_m(), 1e-12);
    EXPECT_EQ(p.size(), params.n_range_bins());
    EXPECT_EQ(p.rx2_down.size(), p.rx1_up.size());
  }
  const FastRangeFft fast(62500, params.n_range_bins());
  // The smallest FFT size with exact output times: 62500 / 375 = 166.67 samples per output, on a
  // grid of 1/6 sample.
  EXPECT_EQ(fast.design().fft_size, 375);
  EXPECT_NEAR(fast.design().decimation, 62500.0 / 375.0, 1e-12);
  EXPECT_EQ(fast.design().time_steps, 6);
}

TEST(RangeFft, FastFallsBackToFullWhenTheBandIsTooWide) {
  // 4 m is 187 bins at every sweep length. 0.5 ms sweeps (6250 samples per half, 4 m at 744 kHz)
  // are the shortest the stage-1 designs serve; 0.4 ms (5000 samples, 930 kHz) and 0.5 ms
  // beyond ~4.3 m fold in too much modulator noise even with the (8, 5) stage 1.
  EXPECT_TRUE(FastRangeFft::applicable(6250, 187));
  EXPECT_FALSE(FastRangeFft::applicable(5000, 187));
  EXPECT_FALSE(FastRangeFft::applicable(6250, 281));  // 6 m
  RadarParams params;
  RangeProcessor processor(params, RangeFftOptions{RangeFftMode::Fast});
  EXPECT_EQ(processor.mode_for(5000, 187), RangeFftMode::Full);
  EXPECT_EQ(processor.mode_for(6250, 187), RangeFftMode::Fast);
  EXPECT_EQ(processor.mode_for(25000, 187), RangeFftMode::Fast);
  EXPECT_EQ(processor.mode_for(62500, 187), RangeFftMode::Fast);
  EXPECT_THROW(FastRangeFft(5000, 187), std::invalid_argument);
}

TEST(RangeFft, FastPicksTheLargestStageOneDecimationTheBandAllows) {
  // (D1, p) per sweep length at 4 m (radar_io/signal/range_fft_fast.hpp), each within both alias limits.
  const struct {
    long samples_per_half;
    int factor, order;
  } cases[] = {{62500, 32, 2}, {25000, 32, 3}, {18750, 16, 3}, {12500, 8, 3}, {9375, 8, 4}, {6250, 8, 5}};
  for (const auto& c : cases) {
    const FastRangeFft fast(c.samples_per_half, 187);
    const FastRangeDesign& d = fast.design();
    EXPECT_EQ(d.stage1_factor, c.factor) << c.samples_per_half;
    EXPECT_EQ(d.stage1_order, c.order) << c.samples_per_half;
    EXPECT_LE(d.alias_db, kMaxStage1AliasDb) << c.samples_per_half;
    EXPECT_LE(d.folded_noise_v, kMaxFoldedNoiseV) << c.samples_per_half;
    EXPECT_GE(d.decimation, 2.0 * d.stage1_factor) << c.samples_per_half;
  }
}

TEST(RangeFft, SingleToneLandsWithinAQuarterBinInBothHalves) {
  const RadarParams params;
  const double lambda = params.wavelength_m(), bin = params.range_resolution_m();
  for (double range : {0.52, 1.2345, 2.71, 3.9}) {
    for (double v : {0.0, 0.35}) {
      const RadarEcho echo = render({echo_at(range, 0.05, 10.0, v)}, params, quiet_sim());
      const double k_doppler = 2.0 * v / lambda * 0.5 * params.t_sweep_s;  // f_D T_d
      for (RangeFftMode mode : {RangeFftMode::Fast, RangeFftMode::Full}) {
        const RangeProfile p = transform(echo, params, mode);
        const double k_up = range / bin - k_doppler, k_down = range / bin + k_doppler;
        const auto up = peak_near(p.rx1_up, p.rx2_up, k_up);
        const auto down = peak_near(p.rx1_down, p.rx2_down, k_down);
        ASSERT_TRUE(up && down) << range;
        EXPECT_NEAR(up->bin, k_up, 0.25) << range << " m, " << v << " m/s";
        EXPECT_NEAR(down->bin, k_down, 0.25) << range << " m, " << v << " m/s";
        EXPECT_NEAR(up->height, 0.05, 0.05 * 0.12) << range;  // within 1 dB
      }
    }
  }
}

TEST(RangeFft, TwoTargetsTwoBinsApartAreResolved) {
  // Two equal echoes 2 bins apart whose carrier phases differ by pi/2 (2 bins plus 0.27 mm).
  // A Blackman window's -6 dB main lobe is 2.3 bins wide: in-phase targets this close merge,
  // quadrature ones show two maxima with a dip between.
  const RadarParams params;
  const double bin = params.range_resolution_m(), lambda = params.wavelength_m();
  const double r1 = 60 * bin;
  const double carrier_step = std::remainder(4.0 * M_PI * 2 * bin / lambda, 2.0 * M_PI);
  const double r2 = r1 + 2 * bin + (M_PI / 2 - carrier_step) * lambda / (4.0 * M_PI);
  const RadarEcho echo = render({echo_at(r1, 0.1), echo_at(r2, 0.1)}, params, quiet_sim());
  for (RangeFftMode mode : {RangeFftMode::Fast, RangeFftMode::Full}) {
    const RangeProfile p = transform(echo, params, mode);
    for (const auto* s : {&p.rx1_up, &p.rx1_down}) {
      const auto m = [&](int k) { return std::abs((*s)[static_cast<std::size_t>(k)]); };
      EXPECT_GT(m(60), m(59));
      EXPECT_GT(m(60), m(61) * 1.1f);
      EXPECT_GT(m(62), m(61) * 1.1f);
      EXPECT_GT(m(62), m(63));
    }
  }
}

TEST(RangeFft, DoaPhaseSignAndValueForKnownAngles) {
  // Contract section 5: dphi = arg(S1 conj(S2)) = 2 pi d sin(theta) / lambda, theta > 0
  // towards the sensor's +y. No thermal noise: at 34 dB SNR it alone would scatter dphi by
  // 0.03 rad.
  const RadarParams params;
  const double bin = params.range_resolution_m();
  for (double az_deg : {-60.0, -25.0, 0.0, 15.0, 45.0, 70.0}) {
    const RadarEcho echo = render({echo_at(1.5, 0.1, az_deg)}, params, quiet_sim(0.0));
    const double expected = 2.0 * M_PI * params.rx_spacing_m * std::sin(az_deg * M_PI / 180.0) / params.wavelength_m();
    for (RangeFftMode mode : {RangeFftMode::Fast, RangeFftMode::Full}) {
      const RangeProfile p = transform(echo, params, mode);
      for (bool falling : {false, true}) {
        const auto pk =
            falling ? peak_near(p.rx1_down, p.rx2_down, 1.5 / bin) : peak_near(p.rx1_up, p.rx2_up, 1.5 / bin);
        ASSERT_TRUE(pk);
        EXPECT_NEAR(wrap_rad(pk->dphi - expected), 0.0, 0.02) << az_deg << " deg";
        const double theta_deg =
            std::asin(params.wavelength_m() * pk->dphi / (2.0 * M_PI * params.rx_spacing_m)) * 180.0 / M_PI;
        EXPECT_NEAR(theta_deg, az_deg, 1.0);
        if (az_deg != 0.0) {
          EXPECT_EQ(pk->dphi > 0.0, az_deg > 0.0);
        }
      }
    }
  }
}

// Worst fast-vs-reference differences of the fitted peaks (both halves).
struct Agreement {
  double bin = 0.0, db = 0.0, rad = 0.0;
  int sweeps = 0;
};

// Item 3 of the issue: one echo per sweep at 20, 30 and 45 dB SNR (peak over noise_v per bin)
// from 0.37 m up to max_range, fast and full transforms of the same packed words.
Agreement fast_vs_full(const RadarParams& params, std::uint64_t seed) {
  const double bin = range_bin_m(params, std::lround(params.sample_rate_hz * params.t_sweep_s) / 2, params.t_sweep_s);
  const SimOptions sim = quiet_sim(0.002);
  Agreement worst;
  for (double snr_db : {20.0, 30.0, 45.0}) {
    for (double range = 0.37; range < params.max_range_m; range += 0.29) {
      const double amplitude = sim.noise_v * std::pow(10.0, snr_db / 20.0);
      const double az = -50.0 + 9.0 * worst.sweeps;
      const RadarEcho echo = render({echo_at(range, amplitude, std::fmod(az, 70.0), 0.2)}, params, sim, ++seed);
      const RangeProfile fast = transform(echo, params, RangeFftMode::Fast);
      const RangeProfile full = transform(echo, params, RangeFftMode::Full);
      for (bool falling : {false, true}) {
        const auto& f1 = falling ? fast.rx1_down : fast.rx1_up;
        const auto& f2 = falling ? fast.rx2_down : fast.rx2_up;
        const auto& r1 = falling ? full.rx1_down : full.rx1_up;
        const auto& r2 = falling ? full.rx2_down : full.rx2_up;
        const auto pf = peak_near(f1, f2, range / bin), pr = peak_near(r1, r2, range / bin);
        EXPECT_TRUE(pf && pr) << range;
        if (!pf || !pr) continue;
        worst.bin = std::max(worst.bin, std::abs(pf->bin - pr->bin));
        worst.db = std::max(worst.db, std::abs(20.0 * std::log10(pf->height / pr->height)));
        // Phase difference at the reference's maximum bin in both.
        const auto k = static_cast<std::size_t>(std::lround(pr->bin));
        const double dphi_fast = std::arg(f1[k] * std::conj(f2[k])), dphi_full = std::arg(r1[k] * std::conj(r2[k]));
        worst.rad = std::max(worst.rad, std::abs(wrap_rad(dphi_fast - dphi_full)));
      }
      ++worst.sweeps;
    }
  }
  return worst;
}

TEST(RangeFft, FastAgreesWithTheReferenceOverRangesAndSnrs) {
  // Within 0.1 bin, 0.5 dB and 0.02 rad (Rx1-Rx2 phase) for targets above 20 dB SNR up to
  // max_range, on the same packed words (default 5 ms sweeps).
  const Agreement worst = fast_vs_full(RadarParams{}, 10);
  std::printf("fast vs full over %d sweeps: max |d bin| %.4f, max |d height| %.3f dB, max |d dphi| %.4f rad\n",
              worst.sweeps, worst.bin, worst.db, worst.rad);
  RecordProperty("max_bin_difference", std::to_string(worst.bin));
  RecordProperty("max_height_difference_db", std::to_string(worst.db));
  RecordProperty("max_phase_difference_rad", std::to_string(worst.rad));
  EXPECT_LT(worst.bin, 0.1);
  EXPECT_LT(worst.db, 0.5);
  EXPECT_LT(worst.rad, 0.02);
}

TEST(RangeFft, FastMatchesTheReferenceBinByBinOnACleanSweep) {
  // Without thermal noise, every kept bin of the fast path (beyond the crosstalk's skirt) lies
  // within 1% of the strongest echo of the reference.
  const RadarParams params;
  const RadarEcho echo =
      render({echo_at(0.8, 0.2, 20.0), echo_at(2.2, 0.05, -30.0, 0.1), echo_at(3.7, 0.03)}, params, quiet_sim(0.0));
  const RangeProfile fast = transform(echo, params, RangeFftMode::Fast);
  const RangeProfile full = transform(echo, params, RangeFftMode::Full);
  double worst = 0.0;
  for (int k = 8; k < full.size(); ++k)
    for (auto member : {&RangeProfile::rx1_up, &RangeProfile::rx2_up, &RangeProfile::rx1_down, &RangeProfile::rx2_down})
      worst = std::max(worst, static_cast<double>(std::abs((fast.*member)[static_cast<std::size_t>(k)] -
                                                           (full.*member)[static_cast<std::size_t>(k)])));
  EXPECT_LT(worst, 0.002) << "largest bin difference " << worst << " V";
}

TEST(RangeFft, FastServesEverySweepOfAMultiSweepMessage) {
  // Three 0.5 ms sweeps back to back (N_s = 12500, a whole number of words): sweep 1 starts 4
  // samples into the 8-sample stage-1 grid, and its neighbours' samples replace the padding.
  RadarParams params;
  params.t_sweep_s = 0.5e-3;
  RadarEcho message = render({echo_at(1.3, 0.1, 25.0)}, params, quiet_sim(0.0), 1);
  for (std::uint64_t seed : {2, 3}) {
    const RadarEcho next =
        render({echo_at(1.3 + 0.1 * static_cast<double>(seed), 0.1, -10.0)}, params, quiet_sim(0.0), seed);
    message.packed_echo.insert(message.packed_echo.end(), next.packed_echo.begin(), next.packed_echo.end());
  }
  message.n_sweeps = 3;
  std::vector<SweepProfile> fast, full;
  RangeProcessor(params, RangeFftOptions{RangeFftMode::Fast}).process(message, fast);
  RangeProcessor(params, RangeFftOptions{RangeFftMode::Full}).process(message, full);
  ASSERT_EQ(fast.size(), 3u);
  ASSERT_EQ(full.size(), 3u);
  for (std::size_t j = 0; j < 3; ++j) {
    double worst = 0.0;
    for (int k = 8; k < full[j].profile.size(); ++k)
      for (auto member :
           {&RangeProfile::rx1_up, &RangeProfile::rx2_up, &RangeProfile::rx1_down, &RangeProfile::rx2_down})
        worst = std::max(worst, static_cast<double>(std::abs((fast[j].profile.*member)[static_cast<std::size_t>(k)] -
                                                             (full[j].profile.*member)[static_cast<std::size_t>(k)])));
    EXPECT_LT(worst, 0.002) << "sweep " << j << ": largest bin difference " << worst << " V";
  }
}

// The same agreement at the RDK's shorter sweeps (4 m: 744 kHz at 0.5 ms), at least one per
// stage-1 design, each through the fast path (not the fallback).
class FastAtSweepLength : public ::testing::TestWithParam<double> {
 protected:
  RadarParams params() const {
    RadarParams p;
    p.t_sweep_s = GetParam() * 1e-3;
    return p;
  }
};

TEST_P(FastAtSweepLength, AgreesWithTheReferenceOverRangesAndSnrs) {
  const RadarParams p = params();
  const long n_half = std::lround(p.sample_rate_hz * p.t_sweep_s) / 2;
  ASSERT_TRUE(FastRangeFft::applicable(n_half, p.n_range_bins()));
  const FastRangeDesign d = FastRangeFft(n_half, p.n_range_bins()).design();
  const Agreement worst = fast_vs_full(p, 100);
  std::printf(
      "%.5g ms, stage 1 (%d, %d), L %d, P %d: fast vs full over %d sweeps: max |d bin| %.4f, max |d height| %.3f dB, "
      "max |d dphi| %.4f rad\n",
      GetParam(), d.stage1_factor, d.stage1_order, d.fft_size, d.time_steps, worst.sweeps, worst.bin, worst.db,
      worst.rad);
  EXPECT_LT(worst.bin, 0.1);
  EXPECT_LT(worst.db, 0.5);
  EXPECT_LT(worst.rad, 0.02);
}

TEST_P(FastAtSweepLength, MatchesTheReferenceBinByBinOnACleanSweep) {
  const RadarParams p = params();
  const RadarEcho echo =
      render({echo_at(0.8, 0.2, 20.0), echo_at(2.2, 0.05, -30.0, 0.1), echo_at(3.7, 0.03)}, p, quiet_sim(0.0));
  const RangeProfile fast = transform(echo, p, RangeFftMode::Fast);
  const RangeProfile full = transform(echo, p, RangeFftMode::Full);
  ASSERT_EQ(fast.size(), full.size());
  double worst = 0.0;
  for (int k = 8; k < full.size(); ++k)
    for (auto member : {&RangeProfile::rx1_up, &RangeProfile::rx2_up, &RangeProfile::rx1_down, &RangeProfile::rx2_down})
      worst = std::max(worst, static_cast<double>(std::abs((fast.*member)[static_cast<std::size_t>(k)] -
                                                           (full.*member)[static_cast<std::size_t>(k)])));
  EXPECT_LT(worst, 0.002) << "largest bin difference " << worst << " V";
}

// 0.50008 ms: 6251 = 7 * 19 * 47 samples per half share no factor with any FFT size, so the FFT
// inputs' times lie on the capped grid of 1/204 sample (design().time_steps), not exactly.
INSTANTIATE_TEST_SUITE_P(RangeFft, FastAtSweepLength, ::testing::Values(0.5, 0.50008, 0.75, 1.0, 1.5, 2.0, 5.0),
                         [](const ::testing::TestParamInfo<double>& info) {
                           return std::to_string(std::lround(info.param * 1e6)) + "ns";
                         });

}  // namespace
}  // namespace omni
