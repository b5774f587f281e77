#include "doppler/subbin_bias.hpp"

#include <algorithm>
#include <cmath>

#include "doppler/peaks.hpp"
#include "radar_io/core/range_axis.hpp"

namespace omni {
namespace {

double interpolate(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const std::size_t i = static_cast<std::size_t>(it - xs.begin());
  const double t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
  return ys[i - 1] + t * (ys[i] - ys[i - 1]);
}

}  // namespace

SubBinCorrection::SubBinCorrection(int n_table) {
  const int n = std::max(3, n_table);
  for (int i = 0; i < n; ++i) {
    const double delta = -0.5 + static_cast<double>(i) / (n - 1);
    // Samples at bins -1, 0, +1 of a tone at `delta`.
    const auto fit = fit_gaussian3(std::abs(blackman_kernel(-1.0 - delta)), std::abs(blackman_kernel(-delta)),
                                   std::abs(blackman_kernel(1.0 - delta)));
    const double fitted = fit ? fit->offset_bins : delta;
    true_.push_back(delta);
    fitted_.push_back(fitted);
    max_bias_bins_ = std::max(max_bias_bins_, std::abs(fitted - delta));
  }
}

double SubBinCorrection::fitted_offset(double true_offset_bins) const {
  return interpolate(true_, fitted_, true_offset_bins);
}

double SubBinCorrection::correct(double fitted_offset_bins) const {
  return interpolate(fitted_, true_, fitted_offset_bins);
}

}  // namespace omni
