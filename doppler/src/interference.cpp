#include "doppler/interference.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace omni {

double sweep_noise_floor(const RangeProfile& profile, int first_bin) {
  // Per bin, the mean power of the four spectra; the median over bins of its square root is
  // the floor. (The median of a root is the root of the median: one root per sweep.)
  thread_local std::vector<float> values;
  values.clear();
  const std::size_t n =
      std::min({profile.rx1_up.size(), profile.rx2_up.size(), profile.rx1_down.size(), profile.rx2_down.size()});
  for (std::size_t k = static_cast<std::size_t>(std::max(0, first_bin)); k < n; ++k)
    values.push_back(0.25f * (std::norm(profile.rx1_up[k]) + std::norm(profile.rx2_up[k]) +
                              std::norm(profile.rx1_down[k]) + std::norm(profile.rx2_down[k])));
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return std::sqrt(static_cast<double>(*mid));
}

bool InterferenceGuard::flag(const RangeProfile& profile, int first_bin) {
  const double floor = sweep_noise_floor(profile, first_bin);
  if (history_.size() >= 5) {
    std::vector<double>& sorted = scratch_;
    sorted.assign(history_.begin(), history_.end());
    const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
    std::nth_element(sorted.begin(), mid, sorted.end());
    if (floor > *mid * std::pow(10.0, options_.jump_db / 20.0)) {
      ++flagged_;
      return true;
    }
  }
  history_.push_back(floor);
  if (static_cast<int>(history_.size()) > options_.history_sweeps) history_.pop_front();
  return false;
}

}  // namespace omni
