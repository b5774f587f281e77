#include "radar_io/core/range_axis.hpp"

#include <cmath>

namespace omni {

double blackman_kernel(double delta_bins) {
  constexpr double kCoef[3] = {0.42, 0.25, 0.04};
  // sin(pi (d - m)) = (-1)^m sin(pi d): one sine for all five terms.
  const double s = std::sin(M_PI * delta_bins);
  double sum = 0.0;
  for (int m = -2; m <= 2; ++m) {
    const double x = delta_bins - m;
    const double sinc = std::abs(x) < 1e-9 ? 1.0 : ((m % 2 == 0) ? s : -s) / (M_PI * x);
    sum += kCoef[std::abs(m)] * sinc;
  }
  return sum / kCoef[0];
}

}  // namespace omni
