#pragma once
// The built-in scene simulator as a Source ("sim:SCENE.yaml"): drives the scene's trajectory
// and renders one complex range profile per sweep (profile_render.hpp) from the echoes of the
// true radar pose (echo_model.hpp), with odometry drift on the reported pose.

#include <cstdint>
#include <optional>
#include <random>
#include <string>

#include "radar_io/mount.hpp"
#include "radar_io/odometry_drift.hpp"
#include "radar_io/scene.hpp"
#include "radar_io/sim_options.hpp"
#include "radar_io/source.hpp"
#include "radar_io/trajectory.hpp"
#include "radar_io/truth_recorder.hpp"

namespace omni {

class SimSource : public Source {
 public:
  // The TRUE mount is scene.radar_mount when set, else `mapper_mount` (the one the mapper is
  // configured with). Sweeps start every sim.sweep_period_s from t = 0 up to the trajectory's
  // end. Throws std::invalid_argument for sweep_period_s <= 0, noise_v < 0, SimLevel::Raw
  // (this source renders range profiles only) or an invalid trajectory (see Trajectory).
  SimSource(Scene scene, const RadarParams& params, const RadarMount& mapper_mount,
            const SimOptions& sim);

  // The next sweep: stamp_s, the NOISY odometry pose T_world_base and the rendered profile.
  std::optional<Frame> next() override;
  double progress() const override;
  double data_seconds() const override { return last_stamp_s_; }
  // Complete once next() has returned std::nullopt.
  const GroundTruth* truth() const override { return &recorder_.truth(); }
  std::string describe() const override { return "sim:" + scene_.path; }

  // Analytic truth, for tests and plots.
  Iso3 true_T_world_radar(double t_s) const;
  Vec3 true_v_world_radar_mps(double t_s) const;
  const Trajectory& trajectory() const { return trajectory_; }
  const RadarMount& true_mount() const { return true_mount_; }
  int sweep_count() const { return n_sweeps_; }

 private:
  void record_path(double t0_s, double t1_s);

  Scene scene_;
  RadarParams params_;
  SimOptions sim_;
  RadarMount true_mount_;
  Iso3 T_base_radar_;
  Trajectory trajectory_;
  std::mt19937_64 noise_rng_;
  OdometryDrift odometry_;
  TruthRecorder recorder_;
  int n_sweeps_ = 0;
  int next_index_ = 0;
  double last_stamp_s_ = 0.0;
};

}  // namespace omni
