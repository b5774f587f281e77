#include "radar_io/core/radar_option_keys.hpp"

#include <string>

#include "radar_io/core/option_key_builders.hpp"
#include "radar_io/core/option_rules.hpp"

namespace omni {

const OptionKeys<RadarParams>& radar_params_option_keys() {
  static const OptionKeys<RadarParams> table = {
      keys::number<RadarParams>("sample_rate_hz", OMNI_KEY_FIELD(sample_rate_hz), key_range::above(0),
                                "ADC sample rate per channel (Hz)"),
      keys::number<RadarParams>("bandwidth_hz", OMNI_KEY_FIELD(bandwidth_hz), key_range::above(0),
                                "sweep bandwidth of one half sweep (Hz)"),
      keys::number<RadarParams>("carrier_hz", OMNI_KEY_FIELD(carrier_hz), key_range::above(0),
                                "carrier frequency (Hz); wavelength = c / carrier"),
      keys::number<RadarParams>("rx_spacing_m", OMNI_KEY_FIELD(rx_spacing_m), key_range::above(0),
                                "Rx2 offset along the sensor's +y (m)"),
      keys::number<RadarParams>("t_sweep_s", OMNI_KEY_FIELD(t_sweep_s), key_range::closed(0.0005, 0.05),
                                "whole triangular sweep, rising + falling half (s)"),
      keys::number<RadarParams>("max_range_m", OMNI_KEY_FIELD(max_range_m), key_range::left_open(0, 50),
                                "range bins kept up to here (m)"),
  };
  return table;
}

const OptionRules<RadarParams>& radar_params_option_rules() {
  static const OptionRules<RadarParams> rules = {
      {{"rx_spacing_m", "carrier_hz"},
       [](const std::string& p) { return p + "rx_spacing_m < half the wavelength c / (2 " + p + "carrier_hz)"; },
       [](const RadarParams& r, const std::string& p) -> std::optional<std::string> {
         const double half_m = r.wavelength_m() / 2.0;
         if (r.rx_spacing_m < half_m) return std::nullopt;
         return p + "rx_spacing_m (" + format_key_number(r.rx_spacing_m) + ") must be < half the wavelength (" +
                format_key_number(half_m) + "), or the direction of arrival is ambiguous";
       }},
  };
  return rules;
}

void validate(const RadarParams& params) {
  keys::check_options(params, radar_params_option_keys(), radar_params_option_rules(), "radar.");
}

const OptionKeys<RadarMount>& radar_mount_option_keys() {
  static const OptionKeys<RadarMount> table = {
      keys::number<RadarMount>("x", OMNI_KEY_FIELD(x), key_range::any(),
                               "radar position in the base frame, forward (m)"),
      keys::number<RadarMount>("y", OMNI_KEY_FIELD(y), key_range::any(), "radar position in the base frame, left (m)"),
      keys::number<RadarMount>("z", OMNI_KEY_FIELD(z), key_range::any(), "radar position in the base frame, up (m)"),
      keys::number<RadarMount>("roll_deg", OMNI_KEY_FIELD(roll_deg), key_range::closed(-360, 360),
                               "roll about the boresight, applied last (deg)"),
      keys::number<RadarMount>("pitch_deg", OMNI_KEY_FIELD(pitch_deg), key_range::closed(-360, 360),
                               "pitch, applied after yaw (deg)"),
      keys::number<RadarMount>("yaw_deg", OMNI_KEY_FIELD(yaw_deg), key_range::closed(-360, 360),
                               "boresight heading, counter-clockwise from base +x (deg)"),
      keys::flag<RadarMount>("inverted", OMNI_KEY_FIELD(inverted),
                             "mounted upside down (180 deg about the boresight): negates the DOA"),
  };
  return table;
}

void validate(const RadarMount& mount) {
  keys::check_options(mount, radar_mount_option_keys(), {}, "radar.mount.");
}

}  // namespace omni
