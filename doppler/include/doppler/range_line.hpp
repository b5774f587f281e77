#pragma once
// Value types of the Doppler stage: binned range lines, peaks and peak-gradient detections.

#include <optional>
#include <vector>

#include "radar_io/core/types.hpp"

namespace omni {

// Sweeps binned over one accumulation distance of radar travel (thesis 4.4.2). Every per-scan
// quantity is averaged over the bin: stamp, mileage, radar pose.
struct RangeLine {
  double stamp_s = 0.0;
  double mileage_m = 0.0;  // cumulative path length of the radar itself
  Vec3 p_world_radar = Vec3::Zero();
  Eigen::Quaterniond q_world_radar = Eigen::Quaterniond::Identity();
  double bin_m = 0.0;
  int n_sweeps = 0;
  std::vector<float> magnitude;  // per range bin: mean of the sweeps' magnitudes
  std::vector<cfloat> cross;     // per range bin: mean of S1 * conj(S2) (DOA phase)
  std::vector<cfloat> cross_el;  // per range bin: mean of S1 * conj(S3); empty without Rx3
};

// A peak of one range line with its 3-point Gaussian sub-bin fit (thesis 4.5.2).
struct Peak {
  int bin = 0;           // index of the local maximum
  double range_m = 0.0;  // interpolated peak position
  double height = 0.0;   // interpolated peak height (same unit as the magnitudes)
  double fwhm_m = 0.0;   // full width at half maximum of the fitted Gaussian
  double snr_db = 0.0;   // height over the line's noise floor
  // DOA evidence (doa.hpp): sum of Rx1 * conj(Rx2) over the bins this peak owns, weighted with
  // its Gaussian fit, and the sum of the magnitudes of the same terms (for the coherence).
  std::complex<double> doa_cross{0.0, 0.0};
  double doa_cross_abs = 0.0;
  // The same for S1 * conj(S3) (elevation, third receiver); zero without Rx3.
  std::complex<double> doa_cross_el{0.0, 0.0};
  double doa_cross_el_abs = 0.0;
};

// A point of a peak track: v_D / v_R (positive when closing) is the slope of range over radar
// mileage fitted along the track (tracks.hpp); pose and stamp are those of the fit's centre line.
struct Detection {
  double stamp_s = 0.0;
  double range_m = 0.0;
  double ratio = 0.0;        // v_D / v_R = -d(range)/d(mileage), in [-1, 1]
  double fit_rms_m = 0.0;    // RMS residual of the straight-line range fit along the track
  double ratio_sigma = 0.0;  // standard error of ratio: the fit's, or the track's pooled RMS if larger
  // The odometry's part, which the fit's residuals do not see (its walk is smooth over a window):
  // of ratio, from the mileage's walk over the window (|ratio| sigma / sqrt(L)), and of the
  // direction of travel, from the positions' sideways walk over its span (rad). 0 with exact
  // odometry (doppler.odometry_noise_per_sqrt_m = 0).
  double odometry_ratio_sigma = 0.0;
  double direction_sigma_rad = 0.0;
  double height = 0.0;
  double fwhm_m = 0.0;
  double snr_db = 0.0;
  Vec3 p_world_radar = Vec3::Zero();
  Eigen::Quaterniond q_world_radar = Eigen::Quaterniond::Identity();
  Vec3 v_dir_world = Vec3::UnitX();  // unit direction of the radar's own travel
  // Direction of arrival in the sensor's own frame (+ towards the sensor's +y, docs/frames-and-signs.md
  // #direction-of-arrival), averaged over the peak's FWHM and along the track; unset when the SNR or the
  // phase coherence is too low to tell. q_world_radar already holds an inverted mount's 180 deg
  // roll, so q_world_radar * (cos theta, sin theta, 0) is the world bearing for either mount
  // (equivalently: theta is negated for an inverted mount in the mount's un-rolled frame).
  std::optional<double> doa_theta_rad;
  double doa_coherence = 0.0;  // |sum of cross terms| / sum of their magnitudes, [0, 1]
  // Elevation of arrival in the sensor frame (+ towards its +z) from a third receiver (Rx3
  // above Rx1), with the same gates; unset without Rx3.
  std::optional<double> doa_elevation_rad;
  long track_id = -1;
};

}  // namespace omni
