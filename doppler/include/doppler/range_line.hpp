#pragma once
// Value types of the Doppler stage: binned range lines, peaks and peak-gradient detections.

#include <vector>

#include "radar_io/types.hpp"

namespace omni {

// Sweeps binned over one accumulation distance of radar travel (thesis 4.4.2). Every per-scan
// quantity is averaged over the bin: stamp, mileage, radar pose.
struct RangeLine {
  double stamp_s = 0.0;
  double mileage_m = 0.0;                 // cumulative path length of the radar itself
  Vec3 p_world_radar = Vec3::Zero();
  Eigen::Quaterniond q_world_radar = Eigen::Quaterniond::Identity();
  double bin_m = 0.0;
  int n_sweeps = 0;
  std::vector<float> magnitude;           // per range bin: mean of the sweeps' magnitudes
  std::vector<cfloat> cross;              // per range bin: mean of S1 * conj(S2) (DOA phase)
};

// A peak of one range line with its 3-point Gaussian sub-bin fit (thesis 4.5.2).
struct Peak {
  int bin = 0;            // index of the local maximum
  double range_m = 0.0;   // interpolated peak position
  double height = 0.0;    // interpolated peak height (same unit as the magnitudes)
  double fwhm_m = 0.0;    // full width at half maximum of the fitted Gaussian
  double snr_db = 0.0;    // height over the line's noise floor
};

// A peak matched across two consecutive lines: its range change per metre of radar travel gives
// v_D / v_R (positive when closing). Pose, range and direction of travel are those of the
// midpoint between the two lines, where the finite difference is centred.
struct Detection {
  double stamp_s = 0.0;
  double range_m = 0.0;
  double ratio = 0.0;                    // v_D / v_R = -d(range)/d(mileage), in [-1, 1]
  double height = 0.0;
  double fwhm_m = 0.0;
  double snr_db = 0.0;
  Vec3 p_world_radar = Vec3::Zero();
  Eigen::Quaterniond q_world_radar = Eigen::Quaterniond::Identity();
  Vec3 v_dir_world = Vec3::UnitX();      // unit direction of the radar's own travel
};

}  // namespace omni
