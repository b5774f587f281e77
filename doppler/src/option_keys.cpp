#include "doppler/option_keys.hpp"

#include <string>

#include "radar_io/core/option_key_builders.hpp"
#include "radar_io/core/option_rules.hpp"

namespace omni {

const OptionKeys<DopplerOptions>& doppler_option_keys() {
  static const OptionKeys<DopplerOptions> table = {
      keys::number<DopplerOptions>("accumulation_distance_m", OMNI_KEY_FIELD(accumulation_distance_m),
                                   key_range::left_open(0, 1), "radar travel binned into one range line (m)"),
      keys::number<DopplerOptions>("mileage_chord_m", OMNI_KEY_FIELD(mileage_chord_m), key_range::at_least(0),
                                   "radar mileage is summed over chords at least this long (m)"),
      keys::choice<DopplerOptions, MeanKind>("mean", OMNI_KEY_FIELD(mean),
                                             {{"harmonic", MeanKind::Harmonic},
                                              {"geometric", MeanKind::Geometric},
                                              {"arithmetic", MeanKind::Arithmetic},
                                              {"trimmed50", MeanKind::Trimmed50},
                                              {"median", MeanKind::Median}},
                                             "how the sweeps of a bin are averaged"),
      keys::number<DopplerOptions>("d_mute_m", OMNI_KEY_FIELD(d_mute_m), key_range::at_least(0),
                                   "ranges below this are muted (crosstalk, body echo) (m)"),
      keys::number<DopplerOptions>("min_peak_height", OMNI_KEY_FIELD(min_peak_height), key_range::at_least(0),
                                   "absolute floor on peak height (V), 0 = off"),
      keys::number<DopplerOptions>("min_peak_snr_db", OMNI_KEY_FIELD(min_peak_snr_db), key_range::at_least(0),
                                   "peak height above the line's median (dB)"),
      keys::number<DopplerOptions>("value_search_area_per_m", OMNI_KEY_FIELD(value_search_area_per_m),
                                   key_range::above(0), "ValueSearchArea: |ln(I_k / I_k-1)| per metre travelled (1/m)"),
      keys::number<DopplerOptions>("loc_search_area", OMNI_KEY_FIELD(loc_search_area), key_range::above(0),
                                   "LocSearchArea: |range change| per metre travelled (v_R)"),
      keys::number<DopplerOptions>("min_line_travel_m", OMNI_KEY_FIELD(min_line_travel_m), key_range::above(0),
                                   "lines closer than this in mileage are not compared (m)"),
      keys::choice<DopplerOptions, ThresholdKind>(
          "threshold", OMNI_KEY_FIELD(threshold),
          {{"median_snr", ThresholdKind::MedianSnr}, {"cfar", ThresholdKind::Cfar}},
          "peak threshold: over the line's median, or CFAR"),
      keys::choice<DopplerOptions, CfarKind>("cfar.kind", OMNI_KEY_FIELD(cfar.kind),
                                             {{"ca", CfarKind::CellAveraging}, {"os", CfarKind::OrderedStatistic}},
                                             "CFAR: cell-averaging or ordered-statistic"),
      keys::integer<DopplerOptions>("cfar.guard_cells", OMNI_KEY_FIELD(cfar.guard_cells), 0, 50,
                                    "CFAR guard cells per side"),
      keys::integer<DopplerOptions>("cfar.training_cells", OMNI_KEY_FIELD(cfar.training_cells), 1, 200,
                                    "CFAR training cells per side"),
      keys::number<DopplerOptions>("cfar.pfa", OMNI_KEY_FIELD(cfar.pfa), key_range::open(0, 0.5),
                                   "CFAR false-alarm probability per cell"),
      keys::number<DopplerOptions>("cfar.os_rank", OMNI_KEY_FIELD(cfar.os_rank), key_range::left_open(0, 1),
                                   "OS-CFAR rank as a fraction of the training cells"),
      keys::number<DopplerOptions>("interference.jump_db", OMNI_KEY_FIELD(interference.jump_db), key_range::above(0),
                                   "noise-floor jump over the running median that skips a sweep (dB)"),
      keys::integer<DopplerOptions>("interference.history_sweeps", OMNI_KEY_FIELD(interference.history_sweeps), 5,
                                    100000, "sweeps in the running median of the noise floor"),
      keys::flag<DopplerOptions>("skip_first_peak", OMNI_KEY_FIELD(skip_first_peak),
                                 "ignore the first peak of every line (SkipFirstPeak)"),
      keys::flag<DopplerOptions>("range_compensation.enabled", OMNI_KEY_FIELD(range_compensation.enabled),
                                 "apply f_r(d) = (c_a + (d c_b / c_c)^-4)^-1 to the lines"),
      keys::number<DopplerOptions>("range_compensation.c_a", OMNI_KEY_FIELD(range_compensation.c_a),
                                   key_range::above(0), "f_r constant c_a"),
      keys::number<DopplerOptions>("range_compensation.c_b", OMNI_KEY_FIELD(range_compensation.c_b),
                                   key_range::above(0), "f_r constant c_b"),
      keys::number<DopplerOptions>("range_compensation.c_c", OMNI_KEY_FIELD(range_compensation.c_c),
                                   key_range::above(0), "f_r constant c_c (m)"),
      keys::number_list<DopplerOptions>("angle_compensation.azimuth_deg",
                                        OMNI_KEY_FIELD(angle_compensation.azimuth_deg), key_range::closed(-180, 180),
                                        "f_a table: azimuths off the boresight, ascending (deg)"),
      keys::number_list<DopplerOptions>("angle_compensation.factor", OMNI_KEY_FIELD(angle_compensation.factor),
                                        key_range::above(0), "f_a table: intensity factor per azimuth"),
      keys::flag<DopplerOptions>("subbin_correction", OMNI_KEY_FIELD(subbin_correction),
                                 "correct the S-shaped bias of the Gaussian sub-bin fit"),
      keys::number<DopplerOptions>("track_window_m", OMNI_KEY_FIELD(track_window_m), key_range::left_open(0, 2),
                                   "radar travel over which v_D/v_R is fitted along a track (m)"),
      keys::number<DopplerOptions>("travel_direction_m", OMNI_KEY_FIELD(travel_direction_m), key_range::closed(0, 10),
                                   "radar travel over which each detection's direction of travel is averaged (m)"),
      keys::integer<DopplerOptions>("max_track_gap_lines", OMNI_KEY_FIELD(max_track_gap_lines), 0, 100,
                                    "lines a track may miss before it ends"),
      keys::number<DopplerOptions>("max_fit_rms_m", OMNI_KEY_FIELD(max_fit_rms_m), key_range::closed(0, 1),
                                   "largest RMS residual of a track's range fit that is still mapped (m; 0 = off)"),
      keys::number<DopplerOptions>("doa_min_snr_db", OMNI_KEY_FIELD(doa_min_snr_db), key_range::at_least(0),
                                   "weakest detection (dB over the floor) given a DOA side"),
      keys::number<DopplerOptions>("doa_min_coherence", OMNI_KEY_FIELD(doa_min_coherence), key_range::closed(0, 1),
                                   "least phase coherence along a track for a DOA"),
      keys::integer<DopplerOptions>("dynamic_min_fits", OMNI_KEY_FIELD(dynamic_min_fits), 1, 1000,
                                    "consecutive fits with |v_D/v_R| significantly > 1 that mark a track dynamic"),
      keys::number<DopplerOptions>(
          "dynamic_sigma", OMNI_KEY_FIELD(dynamic_sigma), key_range::closed(0, 100),
          "|v_D/v_R| - 1 must exceed this many standard errors of the fit to count as motion (less: alpha = 0, kept)"),
      keys::number<DopplerOptions>("dynamic_ratio_margin", OMNI_KEY_FIELD(dynamic_ratio_margin),
                                   key_range::closed(0, 1),
                                   "|v_D/v_R| - 1 must also exceed this to count as motion (odometry scale error)"),
      keys::number<DopplerOptions>("odometry_noise_per_sqrt_m", OMNI_KEY_FIELD(odometry_noise_per_sqrt_m),
                                   key_range::closed(0, 1),
                                   "odometry's random-walk translation error (m per sqrt(m) travelled, 1 sigma)"),
  };
  return table;
}

const OptionRules<DopplerOptions>& doppler_option_rules() {
  static const OptionRules<DopplerOptions> rules = {};
  return rules;
}

void validate(const DopplerOptions& options) {
  keys::check_options(options, doppler_option_keys(), doppler_option_rules(), "doppler.");
}

}  // namespace omni
