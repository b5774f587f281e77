#pragma once
// The peak-gradient Doppler estimator (thesis 4.5): peaks of consecutive range lines are matched
// (ValueSearchArea / LocSearchArea, eq. 4.7-4.8) and v_D / v_R is read off as the range change
// per metre the radar travelled.

#include <optional>
#include <vector>

#include "doppler/options.hpp"
#include "doppler/range_line.hpp"

namespace omni {

struct PeakGradientStats {
  long lines = 0;
  long peaks = 0;
  long matched = 0;
  long rejected_ratio = 0;   // |v_D / v_R| > 1: impossible in a static scene
  long skipped_still = 0;    // lines compared with too little travel in between
};

// Matches the peaks of `current` against `previous` (one-to-one, nearest range first) and
// returns the detections; `travel_m` is the mileage between the lines (> 0).
std::vector<Detection> match_peaks(const RangeLine& previous, const std::vector<Peak>& previous_peaks,
                                   const RangeLine& current, const std::vector<Peak>& current_peaks,
                                   const DopplerOptions& options, PeakGradientStats& stats);

class PeakGradientEstimator {
 public:
  explicit PeakGradientEstimator(const DopplerOptions& options) : options_(options) {}

  // Consumes the next range line; returns the detections between it and the previous line.
  std::vector<Detection> push(RangeLine line);

  const PeakGradientStats& stats() const { return stats_; }

 private:
  DopplerOptions options_;
  std::optional<RangeLine> previous_;
  std::vector<Peak> previous_peaks_;
  PeakGradientStats stats_;
};

}  // namespace omni
