#pragma once
// Direct FMCW Doppler (thesis eq. 2.15-2.18): a target's rising-half beat is f_R - f_D and its
// falling-half beat f_R + f_D, so pairing the two halves' peaks gives
//   f_R = (f_down + f_up) / 2,   f_D = (f_down - f_up) / 2,   v_r = f_D lambda / 2.
// With R = f c T_d / (2 B) a beat frequency is a range, so in range units the pair reads
// R = (R_down + R_up) / 2 and f_D = (R_down - R_up) B / (c T_d). For the RIC60A at 5 ms one
// range bin is 400 Hz = 1 m/s, too coarse for a robot; the peak gradient stays the default.
// This is for sensors fast enough to resolve it. Pure computation.

#include <vector>

#include "doppler/options.hpp"
#include "doppler/range_line.hpp"
#include "radar_io/core/types.hpp"

namespace omni {

struct FmcwDopplerParams {
  double bandwidth_hz = 7.0e9;         // B, per half sweep
  double t_half_s = 2.5e-3;            // T_d = t_sweep / 2
  double wavelength_m = 0.0049965;     // lambda
  double max_closing_speed_mps = 2.0;  // |v_r| beyond this does not pair

  static FmcwDopplerParams from(const RadarParams& radar, double max_closing_speed_mps);
  // Range shift of each half for a closing speed: f_D c T_d / (2 B), f_D = 2 v / lambda.
  double shift_m(double closing_speed_mps) const;
};

// One target seen in both halves.
struct FmcwTarget {
  double range_m = 0.0;            // (R_up + R_down) / 2
  double doppler_hz = 0.0;         // f_D = (f_down - f_up) / 2
  double closing_speed_mps = 0.0;  // f_D lambda / 2, > 0 closing
  Peak up, down;
};

// Pairs peaks of the rising half with peaks of the falling half: each pair is mutually nearest
// with |R_down - R_up| <= 2 shift_m(max_closing_speed_mps) + tolerance_m (tolerance_m absorbs
// peak-position noise, e.g. half a bin). Inputs in ascending range; output in ascending range.
std::vector<FmcwTarget> pair_fmcw_peaks(const std::vector<Peak>& up, const std::vector<Peak>& down,
                                        const FmcwDopplerParams& params, double tolerance_m);

// The peaks of one sweep's rising and falling Rx1 magnitudes (find_peaks with `options`,
// tolerance half a bin), paired.
std::vector<FmcwTarget> direct_fmcw_doppler(const RangeProfile& profile, const FmcwDopplerParams& params,
                                            const DopplerOptions& options);

}  // namespace omni
