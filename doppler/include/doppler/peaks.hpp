#pragma once
// Peak detection in one range line with 3-point Gaussian sub-bin interpolation (thesis 4.5.2,
// 4.5.4 muting, 4.5.5 minimum height).

#include <optional>
#include <vector>

#include "doppler/options.hpp"
#include "doppler/range_line.hpp"

namespace omni {

// Gaussian g(x) = a exp(-b (x - c)^2) through (k-1, y0), (k, y1), (k+1, y2), in bins.
struct GaussianFit {
  double offset_bins = 0.0;  // c - k, in (-0.5, 0.5] for a true local maximum
  double height = 0.0;       // a
  double fwhm_bins = 0.0;    // 2 sqrt(ln 2 / b)
};

// Fits the Gaussian to three positive samples with y1 >= y0, y1 >= y2. Returns nullopt when the
// samples are not strictly concave in log (flat top) or not positive.
std::optional<GaussianFit> fit_gaussian3(double y0, double y1, double y2);

// Noise floor of a line: the median magnitude of the bins at or beyond first_bin.
double noise_floor(const std::vector<float>& magnitude, int first_bin, std::vector<float>& scratch);

// Peaks of `line` beyond d_mute_m whose height exceeds min_peak_height and either the line's
// median by min_peak_snr_db or the CFAR threshold at their bin, in ascending range order.
std::vector<Peak> find_peaks(const RangeLine& line, const DopplerOptions& options);

}  // namespace omni
