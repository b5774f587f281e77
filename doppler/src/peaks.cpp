#include "doppler/peaks.hpp"
#include "doppler/subbin_bias.hpp"

#include <algorithm>
#include <cmath>

namespace omni {

std::optional<GaussianFit> fit_gaussian3(double y0, double y1, double y2) {
  if (!(y0 > 0.0 && y1 > 0.0 && y2 > 0.0)) return std::nullopt;
  const double l0 = std::log(y0), l1 = std::log(y1), l2 = std::log(y2);
  const double curvature = l0 - 2.0 * l1 + l2;  // = -2 b
  if (!(curvature < 0.0)) return std::nullopt;
  GaussianFit fit;
  fit.offset_bins = 0.5 * (l0 - l2) / curvature;
  const double b = -0.5 * curvature;
  fit.height = std::exp(l1 + b * fit.offset_bins * fit.offset_bins);
  fit.fwhm_bins = 2.0 * std::sqrt(std::log(2.0) / b);
  return fit;
}

double noise_floor(const std::vector<float>& magnitude, int first_bin, std::vector<float>& scratch) {
  const int n = static_cast<int>(magnitude.size());
  if (first_bin >= n) return 0.0;
  scratch.assign(magnitude.begin() + first_bin, magnitude.end());
  const auto mid = scratch.begin() + static_cast<std::ptrdiff_t>(scratch.size() / 2);
  std::nth_element(scratch.begin(), mid, scratch.end());
  return *mid;
}

std::vector<Peak> find_peaks(const RangeLine& line, const DopplerOptions& options) {
  std::vector<Peak> peaks;
  thread_local std::vector<float> compensated;
  const std::vector<float>* source = &line.magnitude;
  if (options.range_compensation.enabled) {
    compensated.resize(line.magnitude.size());
    for (std::size_t k = 0; k < compensated.size(); ++k)
      compensated[k] = static_cast<float>(line.magnitude[k] *
                                          options.range_compensation.factor(static_cast<double>(k) * line.bin_m));
    source = &compensated;
  }
  const auto& m = *source;
  const int n = static_cast<int>(m.size());
  if (n < 3 || line.bin_m <= 0.0) return peaks;
  const int first_bin = std::max(1, static_cast<int>(std::ceil(options.d_mute_m / line.bin_m)));
  static const SubBinCorrection correction;  // tabulated once, read-only afterwards
  std::vector<float> scratch;
  const double floor = noise_floor(m, first_bin, scratch);
  const double median_threshold = floor * std::pow(10.0, options.min_peak_snr_db / 20.0);
  std::vector<float> cfar;
  if (options.threshold == ThresholdKind::Cfar) cfar = cfar_thresholds(m, first_bin, options.cfar);
  for (int k = first_bin; k + 1 < n; ++k) {
    // The left neighbour may lie in the muted zone: it still shapes the fit, but a peak whose
    // maximum is the muted zone's edge slope is rejected by requiring a true local maximum.
    if (!(m[k] > m[k - 1] && m[k] >= m[k + 1])) continue;
    const double local =
        options.threshold == ThresholdKind::Cfar ? cfar[static_cast<std::size_t>(k)] : median_threshold;
    if (m[k] < std::max(options.min_peak_height, local)) continue;
    const auto fit = fit_gaussian3(m[k - 1], m[k], m[k + 1]);
    Peak p;
    p.bin = k;
    double offset = fit ? std::clamp(fit->offset_bins, -0.5, 0.5) : 0.0;
    if (options.subbin_correction) offset = correction.correct(offset);
    p.range_m = (k + offset) * line.bin_m;
    p.height = fit ? fit->height : m[k];
    p.fwhm_m = (fit ? fit->fwhm_bins : 1.0) * line.bin_m;
    p.snr_db = floor > 0.0 ? 20.0 * std::log10(p.height / floor) : 0.0;
    peaks.push_back(p);
  }
  if (options.skip_first_peak && !peaks.empty()) peaks.erase(peaks.begin());
  return peaks;
}

}  // namespace omni
