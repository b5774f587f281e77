#pragma once
// Options of the `usb[:SERIAL]` source (configuration section `radar.usb`; the sweep time is
// radar.t_sweep_s and the sample rate radar.sample_rate_hz).

#include <string>

#include "radar_io/usb/ric_config.hpp"

namespace omni {

struct UsbKitOptions {
  std::string serial;                              // from the URI usb:SERIAL; "" = the first kit found
  int n_sweeps = 1;                                // sweeps per acquisition, back to back (1-50)
  std::string ric_config{usb::kDefaultRicConfig};  // 19 bytes as hex
  std::string vco_table_file;                      // volts, one curve; "" = the 4094-value triangle
  int vco_enable_mask = 1;                         // bit 0 VTUNE1, bit 1 VTUNE2
  double timeout_s = 1.0;                          // a register reply or a sweep not complete within this
  double reset_hold_s = 2.0;                       // radar held in reset at start-up
  double reconnect_min_s = 0.5;                    // first wait after losing the kit; doubles per failure
  double reconnect_max_s = 8.0;                    // longest wait between reconnection attempts
};

}  // namespace omni
