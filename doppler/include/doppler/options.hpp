#pragma once
// Options of the Doppler stage (peak-gradient estimator), with the thesis's defaults.

namespace omni {

enum class MeanKind { Harmonic, Geometric, Arithmetic, Trimmed50, Median };

struct DopplerOptions {
  double accumulation_distance_m = 0.02;  // radar travel binned into one range line
  MeanKind mean = MeanKind::Harmonic;     // how sweeps of a bin are averaged (magnitudes)
  double d_mute_m = 0.30;                 // ranges below this are muted (crosstalk, body echo)
  double min_peak_height = 0.0;           // absolute floor on peak height (volts), 0 = off
  double min_peak_snr_db = 12.0;          // peak height above the line's median, in dB
  double value_search_area_per_m = 500.0; // ValueSearchArea: |ln(I_k/I_k-1)| per metre travelled (5 /cm)
  double loc_search_area = 2.0;           // LocSearchArea: |range change| per metre travelled (2 v_R)
  double min_line_travel_m = 1e-4;        // lines closer than this in mileage are not compared
  // Peaks matched line to line form tracks; v_D / v_R is the slope of a straight-line fit of
  // range over mileage across this much radar travel, centred on the reported point. A track
  // shorter than the window yields nothing (noise rarely forms one). The window holds an odd
  // number of lines, at least 3 (a centred difference over two line spacings).
  double track_window_m = 0.10;
  int max_track_gap_lines = 2;            // lines a track may miss before it ends
};

}  // namespace omni
