#pragma once
// Options of the built-in scene simulator (configuration section `sim`).

#include <cstdint>
#include <string>

namespace omni {

enum class SimLevel { Profile, Raw };

struct SimOptions {
  std::uint64_t seed = 1;
  SimLevel level = SimLevel::Profile;  // Profile: complex range profiles; Raw: packed echoes (sim/raw_sim.hpp)
  double sweep_period_s = 0.01;        // time from one sweep's start to the next (>= t_sweep)
  double noise_v = 0.002;              // std-dev of complex noise per range bin and channel (volts)
  double echo_scale_v = 1.0;           // amplitude of a 1 m^2 reflector at 1 m on boresight (volts)
  double crosstalk_v = 5.0;            // transmit crosstalk peak at 0 m (profile level)
  // Raw level: the crosstalk as a DC of this many volts on each of I and Q. The one-bit ADC
  // spans [-1.2, 3.6] V, so 1.2 sits mid-scale and leaves the echoes +-2.4 V of headroom.
  double raw_crosstalk_v = 1.2;
  double body_echo_v = 0.3;  // steady robot-body / floor echo
  double body_echo_range_m = 0.25;
  double beam_azimuth_3db_deg = 50.0;   // fan beam: half-power half-angle in azimuth
  double beam_elevation_3db_deg = 8.0;  // and in elevation
  int receivers = 2;  // 2: Rx1, Rx2 (the RIC60A); 3: adds Rx3 along the sensor's +z (radar_io/core/types.hpp)
};

}  // namespace omni
