#include "doppler/cfar.hpp"

#include <algorithm>
#include <cmath>

namespace omni {

double ca_cfar_factor(int n_training, double pfa) {
  const double n = static_cast<double>(n_training);
  return n * (std::pow(pfa, -1.0 / n) - 1.0);
}

double os_cfar_factor(int n_training, int k, double pfa) {
  auto pfa_of = [&](double alpha) {
    double p = 1.0;
    for (int i = 0; i < k; ++i) p *= (n_training - i) / (n_training - i + alpha);
    return p;
  };
  double lo = 0.0, hi = 1.0;
  while (pfa_of(hi) > pfa) hi *= 2.0;  // pfa_of falls monotonically with alpha
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (pfa_of(mid) > pfa ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<float> cfar_thresholds(const std::vector<float>& magnitude, int first_bin, const CfarOptions& options) {
  const int n = static_cast<int>(magnitude.size());
  std::vector<float> thresholds(magnitude.size(), 0.0f);
  const int g = options.guard_cells, t = options.training_cells;
  const int n_train = 2 * t;
  const int k = std::clamp(static_cast<int>(std::lround(options.os_rank * n_train)), 1, n_train);
  const double alpha = options.kind == CfarKind::CellAveraging ? ca_cfar_factor(n_train, options.pfa)
                                                               : os_cfar_factor(n_train, k, options.pfa);
  std::vector<double> window;
  window.reserve(static_cast<std::size_t>(n_train));
  for (int c = first_bin; c < n; ++c) {
    window.clear();
    // Leading and lagging training cells; at the line's ends the window slides inwards.
    int lo = c - g - t, hi = c + g + t;
    if (lo < first_bin) hi += first_bin - lo, lo = first_bin;
    if (hi > n - 1) lo -= hi - (n - 1), hi = n - 1;
    lo = std::max(lo, first_bin);
    for (int j = lo; j <= hi; ++j) {
      if (std::abs(j - c) <= g) continue;
      const double m = magnitude[static_cast<std::size_t>(j)];
      window.push_back(m * m);
    }
    if (window.empty()) continue;
    double noise_power = 0.0;
    if (options.kind == CfarKind::CellAveraging) {
      for (double p : window) noise_power += p;
      noise_power /= static_cast<double>(window.size());
    } else {
      const auto rank =
          window.begin() + std::min<std::ptrdiff_t>(k - 1, static_cast<std::ptrdiff_t>(window.size()) - 1);
      std::nth_element(window.begin(), rank, window.end());
      noise_power = *rank;
    }
    thresholds[static_cast<std::size_t>(c)] = static_cast<float>(std::sqrt(alpha * noise_power));
  }
  return thresholds;
}

}  // namespace omni
