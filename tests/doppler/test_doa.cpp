// Direction of arrival: phase -> angle, FWHM ownership of overlapping peaks, coherence gate.
#include <gtest/gtest.h>

#include <cmath>

#include "doppler/binning.hpp"
#include "doppler/doa.hpp"
#include "doppler/peak_gradient.hpp"

namespace omni {
namespace {

constexpr double kLambda = 299792458.0 / 60e9;
constexpr double kD = 1.16e-3;

TEST(Doa, PhaseToAngleMatchesTheContract) {
  for (double theta_deg : {-60.0, -30.0, -10.0, 0.0, 10.0, 30.0, 60.0}) {
    const double theta = theta_deg * M_PI / 180.0;
    const double dphi = 2.0 * M_PI * kD * std::sin(theta) / kLambda;  // arg(S1 conj(S2))
    EXPECT_NEAR(doa_theta_from_phase(dphi, kLambda, kD), theta, 1e-12);
  }
  // Beyond the physical range the result is clamped, never NaN.
  EXPECT_NEAR(doa_theta_from_phase(10.0, kLambda, kD), M_PI / 2, 1e-12);
}

TEST(Doa, CoherenceGate) {
  const std::complex<double> c = std::polar(1.0, 0.5);
  EXPECT_TRUE(doa_theta(3.0 * c, 3.0, kLambda, kD, 0.6));
  // Three unit phasors pointing apart: |sum| / sum|.| = 1/3.
  const std::complex<double> spread = std::polar(1.0, 0.0) + std::polar(1.0, 2.0944) + std::polar(1.0, -1.5);
  EXPECT_FALSE(doa_theta(spread, 3.0, kLambda, kD, 0.6));
  EXPECT_FALSE(doa_theta({0.0, 0.0}, 0.0, kLambda, kD, 0.6));
}

Peak peak_at(double range_m, double height, double fwhm_m) {
  Peak p;
  p.range_m = range_m;
  p.height = height;
  p.fwhm_m = fwhm_m;
  return p;
}

TEST(Doa, HigherPeakOwnsTheOverlap) {
  const double bin = 0.02;
  const std::vector<Peak> peaks = {peak_at(1.00, 2.0, 0.10), peak_at(1.06, 1.0, 0.10)};
  const auto owner = assign_bins_to_peaks(peaks, 100, bin);
  EXPECT_EQ(owner[50], 0);  // 1.00 m
  EXPECT_EQ(owner[52], 0);  // 1.04 m: inside both FWHMs, the higher peak wins
  EXPECT_EQ(owner[54], 1);  // 1.08 m: only the lower peak
  EXPECT_EQ(owner[40], -1);
}

TEST(Doa, AttachAveragesEachPeaksOwnPhase) {
  RangeLine line;
  line.bin_m = 0.02;
  line.cross.assign(100, {0.0f, 0.0f});
  for (int k = 45; k <= 55; ++k) line.cross[k] = std::polar(1.0f, 0.4f);
  for (int k = 70; k <= 80; ++k) line.cross[k] = std::polar(1.0f, -0.9f);
  std::vector<Peak> peaks = {peak_at(1.0, 1.0, 0.06), peak_at(1.5, 1.0, 0.06)};
  attach_doa(line, peaks);
  EXPECT_NEAR(std::arg(peaks[0].doa_cross), 0.4, 1e-6);
  EXPECT_NEAR(std::arg(peaks[1].doa_cross), -0.9, 1e-6);
  EXPECT_NEAR(std::abs(peaks[0].doa_cross) / peaks[0].doa_cross_abs, 1.0, 1e-9);
}

// One sweep of a point target at `range_m` seen at direction cosine u_y (Rx2) and elevation el
// (Rx3 above Rx1), as docs/frames-and-signs.md puts the phase conventions.
RangeProfile three_receiver_sweep(double range_m, double u_y, double el, double bin_m) {
  RangeProfile p;
  p.bin_m = bin_m;
  const std::size_t n = 200;
  for (auto* v : {&p.rx1_up, &p.rx2_up, &p.rx1_down, &p.rx2_down, &p.rx3_up, &p.rx3_down}) v->assign(n, cfloat{});
  const double phi2 = 2.0 * M_PI * kD * u_y / kLambda, phi3 = 2.0 * M_PI * kD * std::sin(el) / kLambda;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = static_cast<double>(k) - range_m / bin_m;
    const float a = static_cast<float>(std::exp(-0.3 * x * x)) + 1e-3f;
    for (auto* v : {&p.rx1_up, &p.rx1_down}) (*v)[k] = cfloat(a, 0.0f);
    for (auto* v : {&p.rx2_up, &p.rx2_down}) (*v)[k] = std::polar(a, static_cast<float>(-phi2));
    for (auto* v : {&p.rx3_up, &p.rx3_down}) (*v)[k] = std::polar(a, static_cast<float>(-phi3));
  }
  return p;
}

TEST(Doa, ThirdReceiverGivesTheElevation) {
  DopplerOptions opt;
  RadarParams radar;
  radar.rx_spacing_m = kD;
  SweepBinner binner(opt);
  PeakGradientEstimator est(opt, radar);
  const double el = 12.0 * M_PI / 180.0, u_y = 0.3;
  std::vector<Detection> out;
  for (int i = 0; i < 40; ++i) {  // 1 cm per sweep, closing at 0.5 v_R
    const double s = 0.01 * i;
    Iso3 T = Iso3::Identity();
    T.translation() = Vec3(s, 0.0, 0.0);
    if (auto line = binner.push(0.05 * i, T, three_receiver_sweep(1.5 - 0.5 * s, u_y, el, 0.0214))) {
      EXPECT_EQ(line->cross_el.size(), line->cross.size());
      for (const Detection& d : est.push(*line)) out.push_back(d);
    }
  }
  ASSERT_FALSE(out.empty());
  for (const Detection& d : out) {
    ASSERT_TRUE(d.doa_elevation_rad);
    EXPECT_NEAR(*d.doa_elevation_rad, el, 1e-3);
    ASSERT_TRUE(d.doa_theta_rad);
    EXPECT_NEAR(std::sin(*d.doa_theta_rad), u_y, 1e-3);
  }
  // Without Rx3 the elevation stays unknown.
  RangeProfile two = three_receiver_sweep(1.0, u_y, el, 0.0214);
  two.rx3_up.clear();
  two.rx3_down.clear();
  SweepBinner b2(opt);
  b2.push(0.0, Iso3::Identity(), two);
  const auto line = b2.flush();
  ASSERT_TRUE(line);
  EXPECT_TRUE(line->cross_el.empty());
}

}  // namespace
}  // namespace omni
