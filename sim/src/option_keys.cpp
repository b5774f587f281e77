#include "sim/option_keys.hpp"

#include <string>

#include "radar_io/core/option_key_builders.hpp"
#include "radar_io/core/option_rules.hpp"

namespace omni {

const OptionKeys<SimOptions>& sim_option_keys() {
  static const OptionKeys<SimOptions> table = {
      keys::count<SimOptions>("seed", OMNI_KEY_FIELD(seed), "random seed of the simulator"),
      keys::choice<SimOptions, SimLevel>("level", OMNI_KEY_FIELD(level),
                                         {{"profile", SimLevel::Profile}, {"raw", SimLevel::Raw}},
                                         "profile: complex range profiles; raw: packed echoes"),
      keys::number<SimOptions>("sweep_period_s", OMNI_KEY_FIELD(sweep_period_s), key_range::left_open(0, 1),
                               "start of one sweep to the next (s)"),
      keys::number<SimOptions>("noise_v", OMNI_KEY_FIELD(noise_v), key_range::at_least(0),
                               "std-dev of complex noise per range bin and channel (V)"),
      keys::number<SimOptions>("echo_scale_v", OMNI_KEY_FIELD(echo_scale_v), key_range::above(0),
                               "echo of a 1 m^2 reflector at 1 m on boresight (V)"),
      keys::number<SimOptions>("crosstalk_v", OMNI_KEY_FIELD(crosstalk_v), key_range::at_least(0),
                               "transmit crosstalk peak at 0 m (V)"),
      keys::number<SimOptions>(
          "raw_crosstalk_v", OMNI_KEY_FIELD(raw_crosstalk_v), key_range::closed(-1.2, 3.6),
          "raw level: crosstalk as a DC on each of I and Q (V); the one-bit ADC spans [-1.2, 3.6] V"),
      keys::number<SimOptions>("body_echo_v", OMNI_KEY_FIELD(body_echo_v), key_range::at_least(0),
                               "steady robot-body / floor echo (V)"),
      keys::number<SimOptions>("body_echo_range_m", OMNI_KEY_FIELD(body_echo_range_m), key_range::at_least(0),
                               "range of the body echo (m)"),
      keys::number<SimOptions>("beam_azimuth_3db_deg", OMNI_KEY_FIELD(beam_azimuth_3db_deg),
                               key_range::left_open(0, 90), "half-power half-angle of the beam in azimuth (deg)"),
      keys::number<SimOptions>("beam_elevation_3db_deg", OMNI_KEY_FIELD(beam_elevation_3db_deg),
                               key_range::left_open(0, 90), "half-power half-angle of the beam in elevation (deg)"),
      keys::integer<SimOptions>("receivers", OMNI_KEY_FIELD(receivers), 2, 3,
                                "receivers per radar: 2 (Rx1, Rx2) or 3 (Rx3 along the sensor's +z: elevation DOA)"),
  };
  return table;
}

const OptionRules<SimOptions>& sim_option_rules() {
  static const OptionRules<SimOptions> rules = {};
  return rules;
}

void validate(const SimOptions& options) {
  keys::check_options(options, sim_option_keys(), sim_option_rules(), "sim.");
}

}  // namespace omni
