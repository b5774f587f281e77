#pragma once
// Intensity compensation of detected peaks (thesis 4.7.4 - 4.7.6): range compensation f_r and
// angle-sensitivity compensation f_a with its window, and the calibration of the f_a table.

#include <vector>

namespace omni {

// f_r(d) = (c_a + (d c_b / c_c)^-4)^-1 (thesis 4.7.4). 0 at d = 0, 1 / c_a far away.
struct RangeCompensation {
  bool enabled = false;
  double c_a = 1.0, c_b = 1.0, c_c = 1.0;
  double factor(double range_m) const;
};

// f_a over the azimuth off the boresight (sensor frame), linearly interpolated; 1 outside the
// table or when it is empty.
struct AngleCompensation {
  std::vector<double> azimuth_deg;  // ascending
  std::vector<double> factor;       // same length
  double factor_at(double azimuth_deg_value) const;
};

// The angle compensation window (eq. 4.12): w(x) = 1 + (f_a - 1) exp(-(x - p_x)^2 / p_w^2) for
// a peak at p_x. Eq. 4.13 as printed (p_w = (fwhm/4)^2 / (4 ln 2)) is not a length, so the width
// is taken from the peak itself: p_w^2 = fwhm^2 / (4 ln 2), i.e. the window falls halfway to 1
// at +-fwhm / 2, exactly the shape of the fitted peak.
double angle_window(double x_m, double peak_m, double fwhm_m, double f_a);

// One sweep of a calibration run: the radar's yaw and the echo summed over the reflector's range
// window, per receiver.
struct CalibrationSample {
  double yaw_rad = 0.0;
  double s_rx1 = 0.0, s_rx2 = 0.0;
};

// The f_a table from a turn on the spot past a reflector (thesis 4.7.5): the samples are binned
// over n_bins orientations (bins centred on multiples of 360 / n_bins deg); the orientation of the strongest response
// is taken as the boresight (azimuth 0); per bin f_a = (m / s_rx1 + m / s_rx2) / 2 with m the largest bin mean of
// either receiver. Bins without samples are left out of the table.
AngleCompensation calibrate_angle_table(const std::vector<CalibrationSample>& samples, int n_bins);

}  // namespace omni
