#pragma once
// Options of the Doppler stage (peak-gradient estimator), with the thesis's defaults.

#include "doppler/cfar.hpp"
#include "doppler/compensation.hpp"
#include "doppler/interference.hpp"

namespace omni {

// How a peak's minimum height is set: over the line's median (min_peak_snr_db), or by CFAR.
enum class ThresholdKind { MedianSnr, Cfar };

enum class MeanKind { Harmonic, Geometric, Arithmetic, Trimmed50, Median };

struct DopplerOptions {
  double accumulation_distance_m = 0.02;  // radar travel binned into one range line
  // Radar mileage is summed over chords at least this long (radar_io/core/mileage.hpp): summed
  // 5 ms steps of a jittery odometry overstate the path by 1-3 %, and v_D / v_R with it.
  double mileage_chord_m = 0.02;
  MeanKind mean = MeanKind::Harmonic;  // how sweeps of a bin are averaged (magnitudes)
  double d_mute_m = 0.30;              // ranges below this are muted (crosstalk, body echo)
  double min_peak_height = 0.0;        // absolute floor on peak height (volts), 0 = off
  double min_peak_snr_db = 12.0;       // peak height above the line's median, in dB
  ThresholdKind threshold = ThresholdKind::MedianSnr;
  CfarOptions cfar;                        // used when threshold == Cfar
  double value_search_area_per_m = 500.0;  // ValueSearchArea: |ln(I_k/I_k-1)| per metre travelled (5 /cm)
  double loc_search_area = 2.0;            // LocSearchArea: |range change| per metre travelled (2 v_R)
  bool subbin_correction = true;           // undo the Gaussian fit's S-bias (subbin_bias.hpp)
  double min_line_travel_m = 1e-4;         // lines closer than this in mileage are not compared
  // Peaks matched line to line form tracks; v_D / v_R is the slope of a straight-line fit of
  // range over mileage across this much radar travel, centred on the reported point. A track
  // shorter than the window yields nothing (noise rarely forms one). The window holds an odd
  // number of lines, at least 3 (a centred difference over two line spacings).
  double track_window_m = 0.10;
  // Each detection's direction of travel is the radar's path over this much travel before the
  // window's newest line, summed in the radar's own frame (travel_direction.hpp): a 0.1 m window's
  // chord alone carries the odometry's sideways jitter (0.9 deg at 5 mm/sqrt(m)); 0.3 m has 0.5 deg.
  // Right where the radar keeps its direction of travel in its own frame over that span (a wheeled
  // base, straight or on a steady turn), not for a platform that moves sideways at will (a drone).
  // At most the window (the default): the window's chord.
  double travel_direction_m = 0.0;
  int max_track_gap_lines = 2;  // lines a track may miss before it ends
  // A static reflector's range is a smooth curve of mileage: over one fit window it is a
  // straight line to well under a millimetre. A fit whose RMS residual exceeds this took peaks
  // of two reflectors (tracks that crossed or swapped) and is not mapped. 0 = off.
  double max_fit_rms_m = 0.004;
  // Direction of arrival: a side is only reported for detections at least this strong and with
  // at least this phase coherence along the track; otherwise the side is unknown.
  double doa_min_snr_db = 15.0;
  double doa_min_coherence = 0.6;
  // Dynamic targets: a track whose fitted |v_D / v_R| exceeds 1 significantly in this many
  // consecutive fits is marked dynamic and never mapped again while it is tracked.
  int dynamic_min_fits = 2;
  // "Significantly": by more than dynamic_sigma standard errors of the fit (Detection::ratio_sigma)
  // and by more than dynamic_ratio_margin (odometry scale error, sub-bin bias). A static
  // reflector near the direction of travel has v_D / v_R = cos(alpha) close to 1, and noise takes
  // single fits just above 1: such a fit is the edge of the physical range (alpha = 0), not
  // motion. It is clamped to +-1, mapped like any other fit, and counted (edge_ratio).
  double dynamic_sigma = 3.0;
  double dynamic_ratio_margin = 0.02;
  // The odometry's random-walk translation error, m per sqrt(m) travelled (1 sigma). Over a fit
  // window of L metres it makes v_D / v_R uncertain by this / sqrt(L) (1.6 % at 5 mm/sqrt(m) and
  // L = 0.1 m), which the fit's residuals see only in part (the walk is smooth over a window).
  double odometry_noise_per_sqrt_m = 0.005;
  InterferenceOptions interference;      // sweeps with a jumping noise floor are skipped
  bool skip_first_peak = false;          // SkipFirstPeak: ignore each line's first peak
  RangeCompensation range_compensation;  // f_r applied to each line before peak detection
  AngleCompensation angle_compensation;  // f_a applied to mapped intensities (empty: off)
};

}  // namespace omni
