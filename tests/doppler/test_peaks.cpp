// Peak detection and the 3-point Gaussian fit against analytic signals.
#include <gtest/gtest.h>

#include <cmath>

#include "doppler/peaks.hpp"

namespace omni {
namespace {

RangeLine line_with_gaussians(const std::vector<std::array<double, 3>>& peaks_abc, double floor, int n_bins = 200,
                              double bin_m = 0.0214) {
  RangeLine line;
  line.bin_m = bin_m;
  line.magnitude.assign(static_cast<std::size_t>(n_bins), static_cast<float>(floor));
  for (int k = 0; k < n_bins; ++k) {
    for (const auto& [a, b, c] : peaks_abc)
      line.magnitude[static_cast<std::size_t>(k)] += static_cast<float>(a * std::exp(-b * (k - c) * (k - c)));
  }
  return line;
}

TEST(GaussianFit, RecoversExactGaussian) {
  for (double c : {-0.45, -0.2, 0.0, 0.13, 0.37, 0.5}) {
    const double a = 2.5, b = 0.4;
    auto g = [&](double x) { return a * std::exp(-b * (x - c) * (x - c)); };
    const auto fit = fit_gaussian3(g(-1), g(0), g(1));
    ASSERT_TRUE(fit);
    EXPECT_NEAR(fit->offset_bins, c, 1e-9);
    EXPECT_NEAR(fit->height, a, 1e-9);
    EXPECT_NEAR(fit->fwhm_bins, 2.0 * std::sqrt(std::log(2.0) / b), 1e-9);
  }
}

TEST(GaussianFit, RejectsFlatAndNonPositive) {
  EXPECT_FALSE(fit_gaussian3(1.0, 1.0, 1.0));
  EXPECT_FALSE(fit_gaussian3(0.0, 1.0, 0.5));
  EXPECT_FALSE(fit_gaussian3(1.0, 0.5, 1.0));
}

TEST(FindPeaks, SubBinPositionsAndThreshold) {
  // Two strong peaks and one below the SNR threshold (12 dB over a floor of 0.01 = 0.04).
  const RangeLine line = line_with_gaussians({{1.0, 0.5, 40.3}, {0.2, 0.5, 90.8}, {0.02, 0.5, 120.0}}, 0.01);
  DopplerOptions opt;
  opt.subbin_correction = false;  // the peaks are exact Gaussians here
  const auto peaks = find_peaks(line, opt);
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_NEAR(peaks[0].range_m / line.bin_m, 40.3, 0.02);
  EXPECT_NEAR(peaks[1].range_m / line.bin_m, 90.8, 0.05);
  EXPECT_GT(peaks[0].snr_db, 35.0);
}

TEST(FindPeaks, MutesBelowDMute) {
  const RangeLine line = line_with_gaussians({{5.0, 0.5, 5.0}, {1.0, 0.5, 60.0}}, 0.01);
  DopplerOptions opt;
  opt.d_mute_m = 0.30;
  const auto peaks = find_peaks(line, opt);
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_NEAR(peaks[0].range_m / line.bin_m, 60.0, 0.01);
  opt.d_mute_m = 0.05;
  EXPECT_EQ(find_peaks(line, opt).size(), 2u);
}

TEST(FindPeaks, AbsoluteMinimumHeight) {
  const RangeLine line = line_with_gaussians({{1.0, 0.5, 40.0}, {0.2, 0.5, 90.0}}, 0.01);
  DopplerOptions opt;
  opt.min_peak_height = 0.5;
  const auto peaks = find_peaks(line, opt);
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_NEAR(peaks[0].height, 1.01, 0.02);
}

}  // namespace
}  // namespace omni

#include "doppler/subbin_bias.hpp"
#include "sim/profile_render.hpp"

namespace omni {
namespace {

// The S-bias of the Gaussian fit on Blackman-windowed peaks (thesis 4.5.8): measured, then
// removed by the correction table.
TEST(SubBinBias, MeasuredAndCorrectedOnTheBlackmanKernel) {
  const SubBinCorrection corr;
  EXPECT_GT(corr.max_bias_bins(), 0.005);  // the bias is real ...
  EXPECT_LT(corr.max_bias_bins(), 0.1);    // ... and small
  double worst_raw = 0.0, worst_corrected = 0.0;
  for (double delta = -0.5; delta <= 0.5; delta += 0.0137) {
    const auto fit = fit_gaussian3(std::abs(blackman_kernel(-1.0 - delta)), std::abs(blackman_kernel(-delta)),
                                   std::abs(blackman_kernel(1.0 - delta)));
    ASSERT_TRUE(fit);
    worst_raw = std::max(worst_raw, std::abs(fit->offset_bins - delta));
    worst_corrected = std::max(worst_corrected, std::abs(corr.correct(fit->offset_bins) - delta));
  }
  EXPECT_NEAR(worst_raw, corr.max_bias_bins(), 0.01);
  EXPECT_LT(worst_corrected, 0.002);
  // Zero at the bin centre and the bin edge, where both shapes are symmetric.
  EXPECT_NEAR(corr.fitted_offset(0.0), 0.0, 1e-9);
  EXPECT_NEAR(corr.fitted_offset(0.5), 0.5, 1e-6);
}

}  // namespace
}  // namespace omni
