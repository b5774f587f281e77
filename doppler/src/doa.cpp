#include "doppler/doa.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace omni {

std::vector<int> assign_bins_to_peaks(const std::vector<Peak>& peaks, int n_bins, double bin_m) {
  std::vector<int> owner(static_cast<std::size_t>(std::max(0, n_bins)), -1);
  std::vector<int> order(peaks.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return peaks[a].height < peaks[b].height; });
  for (int i : order) {
    const Peak& p = peaks[static_cast<std::size_t>(i)];
    const double half_bins = std::max(0.5, 0.5 * p.fwhm_m / bin_m);
    const double centre = p.range_m / bin_m;
    const int lo = std::max(0, static_cast<int>(std::ceil(centre - half_bins)));
    const int hi = std::min(n_bins - 1, static_cast<int>(std::floor(centre + half_bins)));
    for (int k = lo; k <= hi; ++k) owner[static_cast<std::size_t>(k)] = i;
  }
  return owner;
}

void attach_doa(const RangeLine& line, std::vector<Peak>& peaks) {
  const int n_bins = static_cast<int>(line.cross.size());
  if (n_bins == 0 || line.bin_m <= 0.0) return;
  const std::vector<int> owner = assign_bins_to_peaks(peaks, n_bins, line.bin_m);
  for (Peak& p : peaks) {
    p.doa_cross = {0.0, 0.0};
    p.doa_cross_abs = 0.0;
    p.doa_cross_el = {0.0, 0.0};
    p.doa_cross_el_abs = 0.0;
  }
  const bool elevation = line.cross_el.size() == line.cross.size();
  for (int k = 0; k < n_bins; ++k) {
    const int i = owner[static_cast<std::size_t>(k)];
    if (i < 0) continue;
    Peak& p = peaks[static_cast<std::size_t>(i)];
    const double x = k * line.bin_m - p.range_m;
    const double sigma_m = std::max(p.fwhm_m, line.bin_m) / (2.0 * std::sqrt(2.0 * std::log(2.0)));
    const double w = std::exp(-0.5 * x * x / (sigma_m * sigma_m));
    const std::complex<double> c(line.cross[static_cast<std::size_t>(k)]);
    p.doa_cross += w * c;
    p.doa_cross_abs += w * std::abs(c);
    if (elevation) {
      const std::complex<double> e(line.cross_el[static_cast<std::size_t>(k)]);
      p.doa_cross_el += w * e;
      p.doa_cross_el_abs += w * std::abs(e);
    }
  }
}

double doa_theta_from_phase(double dphi_rad, double wavelength_m, double rx_spacing_m) {
  const double s = wavelength_m * dphi_rad / (2.0 * M_PI * rx_spacing_m);
  return std::asin(std::clamp(s, -1.0, 1.0));
}

std::optional<double> doa_theta(std::complex<double> cross_sum, double cross_abs_sum, double wavelength_m,
                                double rx_spacing_m, double min_coherence) {
  if (!(cross_abs_sum > 0.0)) return std::nullopt;
  if (std::abs(cross_sum) / cross_abs_sum < min_coherence) return std::nullopt;
  return doa_theta_from_phase(std::arg(cross_sum), wavelength_m, rx_spacing_m);
}

}  // namespace omni
