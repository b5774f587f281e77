#include "radar_io/usb/option_keys.hpp"

#include <string>

#include "radar_io/core/option_key_builders.hpp"
#include "radar_io/core/option_rules.hpp"
#include "radar_io/usb/ric_config.hpp"

namespace omni {

const OptionKeys<UsbKitOptions>& usb_kit_option_keys() {
  static const OptionKeys<UsbKitOptions> table = {
      keys::integer<UsbKitOptions>("n_sweeps", OMNI_KEY_FIELD(n_sweeps), 1, 50,
                                   "usb: sweeps per acquisition, back to back (one message each)"),
      keys::text<UsbKitOptions>("ric_config", OMNI_KEY_FIELD(ric_config),
                                "usb: RIC configuration, 19 bytes as hex (other characters separate them)"),
      keys::file_path<UsbKitOptions>(
          "vco_table_file", OMNI_KEY_FIELD(vco_table_file),
          "usb: VCO tuning curve, 2-4096 volts in [0, 3] ('#' comments); \"\" = the 4094-value triangle"),
      keys::integer<UsbKitOptions>("vco_enable_mask", OMNI_KEY_FIELD(vco_enable_mask), 1, 3,
                                   "usb: VCO tuning outputs driven: 1 VTUNE1, 2 VTUNE2, 3 both"),
      keys::number<UsbKitOptions>("timeout_s", OMNI_KEY_FIELD(timeout_s), key_range::left_open(0, 60),
                                  "usb: a register reply or a sweep not complete within this is a timeout (s)"),
      keys::number<UsbKitOptions>("reset_hold_s", OMNI_KEY_FIELD(reset_hold_s), key_range::closed(0, 10),
                                  "usb: the radar is held in reset this long at start-up (s)"),
      keys::number<UsbKitOptions>("reconnect_min_s", OMNI_KEY_FIELD(reconnect_min_s), key_range::left_open(0, 60),
                                  "usb: first wait after losing the kit; doubles per failed attempt (s)"),
      keys::number<UsbKitOptions>("reconnect_max_s", OMNI_KEY_FIELD(reconnect_max_s), key_range::left_open(0, 600),
                                  "usb: longest wait between reconnection attempts (s)"),
  };
  return table;
}

const OptionRules<UsbKitOptions>& usb_kit_option_rules() {
  static const OptionRules<UsbKitOptions> rules = {
      keys::ordered<UsbKitOptions>("reconnect_min_s", OMNI_KEY_FIELD(reconnect_min_s), "<=", "reconnect_max_s",
                                   OMNI_KEY_FIELD(reconnect_max_s)),
      {{"ric_config"},
       [](const std::string& p) { return p + "ric_config holds exactly 19 bytes as hex"; },
       [](const UsbKitOptions& o, const std::string&) -> std::optional<std::string> {
         try {
           usb::parse_ric_config(o.ric_config);
           return std::nullopt;
         } catch (const std::invalid_argument& e) {
           return e.what();
         }
       }},
  };
  return rules;
}

void validate(const UsbKitOptions& options) {
  keys::check_options(options, usb_kit_option_keys(), usb_kit_option_rules(), "radar.usb.");
}

}  // namespace omni
