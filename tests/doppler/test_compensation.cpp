// Range and angle compensation (thesis 4.7.4 - 4.7.6) and the angle-table calibration.
#include <gtest/gtest.h>

#include <cmath>

#include "doppler/compensation.hpp"

namespace omni {
namespace {

TEST(RangeCompensation, ShapeOfFr) {
  RangeCompensation f{true, 0.5, 2.0, 1.0};
  EXPECT_EQ(f.factor(0.0), 0.0);
  EXPECT_NEAR(f.factor(100.0), 2.0, 1e-6);               // 1 / c_a far away
  EXPECT_NEAR(f.factor(0.5), 1.0 / (0.5 + 1.0), 1e-12);  // d c_b / c_c = 1
  EXPECT_LT(f.factor(0.2), f.factor(0.4));
  RangeCompensation off;
  EXPECT_EQ(off.factor(0.3), 1.0);
}

TEST(AngleCompensation, InterpolatesInsideAndIsNeutralOutside) {
  AngleCompensation t{{-60.0, 0.0, 60.0}, {4.0, 1.0, 2.0}};
  EXPECT_NEAR(t.factor_at(0.0), 1.0, 1e-12);
  EXPECT_NEAR(t.factor_at(-30.0), 2.5, 1e-12);
  EXPECT_NEAR(t.factor_at(30.0), 1.5, 1e-12);
  EXPECT_EQ(t.factor_at(75.0), 1.0);
  EXPECT_EQ(AngleCompensation{}.factor_at(10.0), 1.0);
}

TEST(AngleWindow, PeakGetsFaAndFlanksRelax) {
  const double fwhm = 0.05;
  EXPECT_NEAR(angle_window(1.0, 1.0, fwhm, 3.0), 3.0, 1e-12);
  EXPECT_NEAR(angle_window(1.0 + fwhm / 2, 1.0, fwhm, 3.0), 2.0, 1e-9);  // halfway at FWHM/2
  EXPECT_NEAR(angle_window(1.5, 1.0, fwhm, 3.0), 1.0, 1e-9);
}

TEST(Calibration, RecoversAGaussianBeam) {
  // Receivers with a Gaussian pattern (3 dB at 40 deg) turning past a reflector at yaw 70 deg.
  std::vector<CalibrationSample> samples;
  const double hw = 40.0 * M_PI / 180.0;
  for (int i = 0; i < 3600; ++i) {
    const double yaw = -M_PI + 2.0 * M_PI * i / 3600.0;
    const double off = std::remainder(yaw - 70.0 * M_PI / 180.0, 2.0 * M_PI);
    const double g = std::exp(-std::log(2.0) * (off / hw) * (off / hw) / 2.0) + 1e-3;
    samples.push_back({yaw, g, 0.9 * g});
  }
  const AngleCompensation t = calibrate_angle_table(samples, 72);
  ASSERT_EQ(t.azimuth_deg.size(), 72u);
  EXPECT_NEAR(t.factor_at(0.0), 0.5 * (1.0 + 1.0 / 0.9), 0.05);
  // At 40 deg off the boresight the pattern is 3 dB down in amplitude^2: f_a ~ sqrt(2) * f_a(0).
  EXPECT_NEAR(t.factor_at(40.0) / t.factor_at(0.0), std::sqrt(2.0), 0.08);
  EXPECT_NEAR(t.factor_at(-40.0) / t.factor_at(0.0), std::sqrt(2.0), 0.08);
}

}  // namespace
}  // namespace omni
