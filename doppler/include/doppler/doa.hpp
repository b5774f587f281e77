#pragma once
// Direction of arrival from the Rx1-Rx2 phase difference (thesis 2.2.4 and 4.6).

#include <optional>
#include <vector>

#include "doppler/range_line.hpp"

namespace omni {

// For every bin, the index of the peak that owns it: peaks are painted over their FWHM in
// ascending height, so a higher peak's values win where peaks overlap (thesis 4.5.6); -1 where
// no peak covers the bin.
std::vector<int> assign_bins_to_peaks(const std::vector<Peak>& peaks, int n_bins, double bin_m);

// Fills each peak's doa_cross / doa_cross_abs from the line's per-bin Rx1 * conj(Rx2), over the
// bins the peak owns, weighted with the peak's Gaussian fit.
void attach_doa(const RangeLine& line, std::vector<Peak>& peaks);

// theta = asin(lambda dphi / (2 pi d)), clamped to [-pi/2, pi/2]; + towards the sensor's +y.
double doa_theta_from_phase(double dphi_rad, double wavelength_m, double rx_spacing_m);

// The DOA of summed cross terms, or nullopt when the coherence |sum| / abs_sum is below
// min_coherence (phase too noisy to tell a side).
std::optional<double> doa_theta(std::complex<double> cross_sum, double cross_abs_sum, double wavelength_m,
                                double rx_spacing_m, double min_coherence);

}  // namespace omni
