#pragma once
// The S-shaped bias of the 3-point Gaussian fit on real peaks (thesis 4.5.8), corrected.
//
// Range profiles are Blackman-windowed FFTs, so an isolated echo's magnitude follows the
// Blackman kernel, not a Gaussian. Fitting a Gaussian through the three samples around the
// maximum places the peak slightly off between bin centres and edges. The correction tabulates
// the fit's answer for true offsets in [-0.5, 0.5] bin on the analytic kernel and inverts it.

#include <vector>

namespace omni {

class SubBinCorrection {
 public:
  // Tabulates the Gaussian fit on the Blackman kernel at `n_table` true offsets.
  explicit SubBinCorrection(int n_table = 201);

  // The Gaussian fit's offset on the kernel for a true offset in [-0.5, 0.5] bins.
  double fitted_offset(double true_offset_bins) const;
  // The true offset for a fitted offset (inverse of the table; clamped to [-0.5, 0.5]).
  double correct(double fitted_offset_bins) const;
  // Largest |fitted - true| over the table: the bias the correction removes.
  double max_bias_bins() const { return max_bias_bins_; }

 private:
  std::vector<double> true_, fitted_;
  double max_bias_bins_ = 0.0;
};

}  // namespace omni
