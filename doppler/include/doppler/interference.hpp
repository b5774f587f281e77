#pragma once
// Interference guard (thesis future work 7.1.6): a sweep whose noise floor jumps well above the
// running median of recent sweeps (e.g. a 60 GHz WiGig burst) is flagged and kept out of the map.

#include <deque>
#include <vector>

#include "radar_io/core/types.hpp"

namespace omni {

struct InterferenceOptions {
  double jump_db = 10.0;    // floor above the running median that flags a sweep (dB)
  int history_sweeps = 50;  // sweeps in the running median
};

class InterferenceGuard {
 public:
  explicit InterferenceGuard(const InterferenceOptions& options) : options_(options) {}

  // True when the sweep is interfered with and must be skipped. Bins below first_bin (crosstalk,
  // body echo) are ignored. Flagged sweeps do not enter the running median.
  bool flag(const RangeProfile& profile, int first_bin);

  long flagged() const { return flagged_; }

 private:
  InterferenceOptions options_;
  std::deque<double> history_;
  std::vector<double> scratch_;  // the median's working copy, kept to avoid an allocation per sweep
  long flagged_ = 0;
};

// The sweep's noise floor: the median over bins (from first_bin on) of the RMS magnitude of
// the four spectra in that bin.
double sweep_noise_floor(const RangeProfile& profile, int first_bin);

}  // namespace omni
