#pragma once
// Accumulates the simulator's GroundTruth while sweeps are rendered.

#include <cstdint>
#include <optional>
#include <unordered_set>
#include <vector>

#include "radar_io/ground_truth.hpp"

namespace omni {

class TruthRecorder {
 public:
  // `path_step_m` / `path_step_deg`: the radar path keeps a pose at least this often.
  TruthRecorder(std::vector<TruthObject> objects, double surface_cell_m,
                double path_step_m = 0.01, double path_step_deg = 1.0);

  // A surface point (world xy) that gave an echo above the noise floor; kept once per cell.
  void add_seen_surface(const Vec2& p_world_xy);
  // The next true radar pose in time order, sampled finer than the path steps. Kept poses are
  // at most one step apart; the first one is always kept.
  void add_radar_pose(const Iso3& T_world_radar);
  // Keeps the last pose fed. Idempotent.
  void finish();

  const GroundTruth& truth() const { return truth_; }

 private:
  bool exceeds_step(const Iso3& from, const Iso3& to) const;

  GroundTruth truth_;
  std::unordered_set<std::uint64_t> cells_;
  double path_step_m_;
  double path_step_rad_;
  std::optional<Iso3> pending_;  // the latest pose fed, not yet kept
};

}  // namespace omni
