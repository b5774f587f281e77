#include "doppler/compensation.hpp"

#include <algorithm>
#include <cmath>

namespace omni {

double RangeCompensation::factor(double range_m) const {
  if (!enabled) return 1.0;
  if (range_m <= 0.0) return 0.0;
  const double x = range_m * c_b / c_c;
  return 1.0 / (c_a + 1.0 / (x * x * x * x));
}

double AngleCompensation::factor_at(double az) const {
  if (azimuth_deg.empty() || azimuth_deg.size() != factor.size()) return 1.0;
  if (az < azimuth_deg.front() || az > azimuth_deg.back()) return 1.0;
  const auto it = std::upper_bound(azimuth_deg.begin(), azimuth_deg.end(), az);
  if (it == azimuth_deg.end()) return factor.back();
  const std::size_t i = static_cast<std::size_t>(it - azimuth_deg.begin());
  if (i == 0) return factor.front();
  const double t = (az - azimuth_deg[i - 1]) / (azimuth_deg[i] - azimuth_deg[i - 1]);
  return factor[i - 1] + t * (factor[i] - factor[i - 1]);
}

double angle_window(double x_m, double peak_m, double fwhm_m, double f_a) {
  const double p_w2 = fwhm_m * fwhm_m / (4.0 * std::log(2.0));
  if (!(p_w2 > 0.0)) return f_a;
  const double d = x_m - peak_m;
  return 1.0 + (f_a - 1.0) * std::exp(-d * d / p_w2);
}

AngleCompensation calibrate_angle_table(const std::vector<CalibrationSample>& samples, int n_bins) {
  AngleCompensation table;
  if (samples.empty() || n_bins < 2) return table;
  std::vector<double> s1(static_cast<std::size_t>(n_bins), 0.0), s2 = s1, count = s1;
  auto bin_of = [&](double yaw) {
    // Bins centred on multiples of 360 / n_bins (bin 0 centred on -180 deg), so the table's
    // azimuths are the centres of the samples they average.
    const double wrapped = std::remainder(yaw, 2.0 * M_PI);  // [-pi, pi]
    const int b = static_cast<int>(std::floor((wrapped + M_PI) / (2.0 * M_PI) * n_bins + 0.5));
    return b % n_bins;
  };
  for (const CalibrationSample& s : samples) {
    const auto b = static_cast<std::size_t>(bin_of(s.yaw_rad));
    s1[b] += s.s_rx1;
    s2[b] += s.s_rx2;
    count[b] += 1.0;
  }
  double m = 0.0;
  std::size_t best = 0;
  for (std::size_t b = 0; b < s1.size(); ++b) {
    if (count[b] == 0.0) continue;
    s1[b] /= count[b];
    s2[b] /= count[b];
    const double peak = std::max(s1[b], s2[b]);
    if (peak > m) m = peak, best = b;
  }
  const double bin_deg = 360.0 / n_bins;
  std::vector<std::pair<double, double>> rows;
  for (std::size_t b = 0; b < s1.size(); ++b) {
    if (count[b] == 0.0 || s1[b] <= 0.0 || s2[b] <= 0.0) continue;
    double az = (static_cast<double>(b) - static_cast<double>(best)) * bin_deg;
    az = std::remainder(az, 360.0);
    rows.emplace_back(az, 0.5 * (m / s1[b] + m / s2[b]));
  }
  std::sort(rows.begin(), rows.end());
  for (const auto& [az, f] : rows) {
    table.azimuth_deg.push_back(az);
    table.factor.push_back(f);
  }
  return table;
}

}  // namespace omni
