#pragma once
// The radar's mileage: the cumulative path length of the radar itself (not of the base: with a
// lever arm, turning on the spot moves the radar), from its positions fed in time order.

#include <optional>

#include "radar_io/core/types.hpp"

namespace omni {

class RadarMileage {
 public:
  // chord_m = 0: the sum of the straight steps between consecutive positions (finer sampling
  // follows curves more closely). chord_m > 0: the sum of chords at least this long, from one
  // anchor position to the first position that far from it; between anchors the mileage is the
  // last anchor's plus the distance from it, never decreasing. Summed steps of a jittery
  // position (odometry noise of std s per step, across the direction of travel) overstate the
  // path by s^2 / (2 step) per step, 1-3 % at 5 ms steps of a wheel odometry; over a chord of
  // length c the overstatement is that of one step of length c. A chord of c on a turn of radius
  // R understates the arc by c^2 / (24 R^2) (0.07 % at c = 2 cm, R = 0.15 m).
  explicit RadarMileage(double chord_m = 0.0) : chord_m_(chord_m) {}

  void add(const Iso3& T_map_radar);
  double mileage_m() const { return mileage_m_; }

 private:
  double chord_m_;
  std::optional<Vec3> anchor_p_;
  double anchor_mileage_m_ = 0.0;
  double mileage_m_ = 0.0;
};

}  // namespace omni
