// CFAR thresholds: the factor follows from Pfa, and pure noise keeps to the false-alarm rate.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "doppler/cfar.hpp"

namespace omni {
namespace {

// Magnitudes of complex Gaussian noise: Rayleigh amplitude, exponential power.
std::vector<float> noise_line(std::mt19937_64& rng, int n) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<float> m(static_cast<std::size_t>(n));
  for (float& v : m) v = static_cast<float>(std::hypot(g(rng), g(rng)));
  return m;
}

double false_alarm_rate(const CfarOptions& opt) {
  std::mt19937_64 rng(42);
  long cells = 0, alarms = 0;
  for (int line = 0; line < 4000; ++line) {
    const auto m = noise_line(rng, 200);
    const auto t = cfar_thresholds(m, 0, opt);
    for (std::size_t k = 0; k < m.size(); ++k) {
      ++cells;
      alarms += m[k] > t[k] ? 1 : 0;
    }
  }
  return static_cast<double>(alarms) / static_cast<double>(cells);
}

TEST(Cfar, FactorsFromPfa) {
  // N = 1: alpha = Pfa^-1 - 1; OS with k = N equals the largest-of statistic.
  EXPECT_NEAR(ca_cfar_factor(1, 0.01), 99.0, 1e-9);
  const double a = os_cfar_factor(24, 18, 1e-4);
  double p = 1.0;
  for (int i = 0; i < 18; ++i) p *= (24.0 - i) / (24.0 - i + a);
  EXPECT_NEAR(p, 1e-4, 1e-8);
  EXPECT_GT(ca_cfar_factor(24, 1e-6), ca_cfar_factor(24, 1e-3));
}

class CfarPfa : public ::testing::TestWithParam<std::tuple<CfarKind, double>> {};

TEST_P(CfarPfa, PureNoiseKeepsTheFalseAlarmRateWithinFactorTwo) {
  CfarOptions opt;
  opt.kind = std::get<0>(GetParam());
  opt.pfa = std::get<1>(GetParam());
  const double rate = false_alarm_rate(opt);
  EXPECT_GT(rate, opt.pfa / 2.0) << rate;
  EXPECT_LT(rate, opt.pfa * 2.0) << rate;
}

INSTANTIATE_TEST_SUITE_P(Kinds, CfarPfa,
                         ::testing::Combine(::testing::Values(CfarKind::CellAveraging, CfarKind::OrderedStatistic),
                                            ::testing::Values(1e-2, 1e-3)));

TEST(Cfar, StrongTargetExceedsAndMaskedZoneIsIgnored) {
  std::mt19937_64 rng(3);
  auto m = noise_line(rng, 200);
  m[100] = 40.0f;
  for (int k = 0; k < 14; ++k) m[static_cast<std::size_t>(k)] = 1000.0f;  // crosstalk zone
  const auto t = cfar_thresholds(m, 14, CfarOptions{});
  EXPECT_GT(m[100], t[100]);
  EXPECT_EQ(t[5], 0.0f);
  EXPECT_LT(t[20], 10.0f);  // the crosstalk zone is not used for training
}

}  // namespace
}  // namespace omni
