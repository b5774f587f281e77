#pragma once
// Binning of sweeps over an accumulation distance of radar travel (thesis 4.4.2).

#include <optional>
#include <vector>

#include "doppler/options.hpp"
#include "doppler/range_line.hpp"
#include "radar_io/core/mileage.hpp"

namespace omni {

// Mean of `values` of the given kind. Harmonic and geometric means treat values <= 0 as a tiny
// positive floor so that a zero magnitude cannot produce inf or NaN. `scratch` avoids allocation.
double mean_of(MeanKind kind, const std::vector<float>& values, std::vector<float>& scratch);

class SweepBinner {
 public:
  explicit SweepBinner(const DopplerOptions& options);

  // Adds one sweep with the radar pose at its stamp. Bins are the stretches
  // [i, i+1) * accumulation_distance_m of radar mileage; a sweep in a new stretch closes the
  // open bin, which is returned. A bin also closes at kMaxSweepsPerBin (radar standing still).
  std::optional<RangeLine> push(double stamp_s, const Iso3& T_world_radar, const RangeProfile& profile);

  // Emits the partially filled last bin, if it holds any sweep.
  std::optional<RangeLine> flush();

  double mileage_m() const { return mileage_.mileage_m(); }

  static constexpr int kMaxSweepsPerBin = 2000;

 private:
  RangeLine finish_bin();

  DopplerOptions options_;
  RadarMileage mileage_;  // over chords of options.mileage_chord_m
  long bin_index_ = 0;
  // Accumulators of the open bin.
  std::vector<float> magnitudes_;  // sweep-major: [sweep * n_bins + bin], reused across bins
  std::vector<cfloat> cross_sum_;
  std::vector<cfloat> cross_el_sum_;  // S1 conj(S3), only while the sweeps carry Rx3
  double stamp_sum_ = 0.0, mileage_sum_ = 0.0;
  Vec3 p_sum_ = Vec3::Zero();
  Eigen::Vector4d q_sum_ = Eigen::Vector4d::Zero();
  std::optional<Eigen::Quaterniond> q_ref_;
  int n_ = 0;
  double bin_m_ = 0.0;
  std::vector<float> column_, scratch_;
};

}  // namespace omni
