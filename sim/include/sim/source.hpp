#pragma once
// The built-in scene simulator as a Source ("sim:SCENE.yaml"): drives the scene's trajectory
// and renders one complex range profile per sweep (sim/profile_render.hpp) from the echoes of the
// true radar pose (sim/echo_model.hpp), with odometry drift on the reported pose.
//
// 3D and several radars: the trajectory may climb (sim/trajectory.hpp); Frame::T_world_base is then
// the full pose with the true height (odometry drifts in x, y and yaw only). A body with N
// radars (N mapper mounts) renders each sweep for each radar in turn, time-multiplexed as
// sim/sensor_rig.hpp describes, each frame tagged with its Frame::sensor_index.
//
// sim.level raw: each sweep is rendered as packed one-bit RadarEcho words instead (sim/raw_sim.hpp,
// one modulator set per radar) and taken through the decoder and the range transform chosen by
// `range_fft` (radar_io/signal/range_processor.hpp), so the whole chain bits -> range profile runs.

#include <cstdint>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "radar_io/core/mount.hpp"
#include "radar_io/core/source.hpp"
#include "radar_io/signal/range_processor.hpp"
#include "sim/odometry_drift.hpp"
#include "sim/options.hpp"
#include "sim/raw_sim.hpp"
#include "sim/scene.hpp"
#include "sim/sensor_rig.hpp"
#include "sim/trajectory.hpp"
#include "sim/truth_recorder.hpp"

namespace omni {

class SimSource : public Source {
 public:
  // The TRUE mount is scene.radar_mount when set, else `mapper_mount` (the one the mapper is
  // configured with). Sweeps start every sim.sweep_period_s from t = 0 up to the trajectory's
  // end. Throws std::invalid_argument for sweep_period_s <= 0, noise_v < 0, sim.receivers
  // other than 2 or 3 (only 2 at the raw level: the RIC60A's four channels), a raw crosstalk
  // outside the ADC's full scale or an invalid trajectory (see Trajectory); SceneError when the
  // scene lists radar_mounts for more radars. `range_fft` serves the raw level only.
  SimSource(Scene scene, const RadarParams& params, const RadarMount& mapper_mount, const SimOptions& sim,
            const RangeFftOptions& range_fft = {});
  // A body with mapper_mounts.size() radars (the configuration's belief, in sensor_index
  // order); the true mounts follow SensorRig's rules. Throws as above.
  SimSource(Scene scene, const RadarParams& params, const std::vector<RadarMount>& mapper_mounts, const SimOptions& sim,
            const RangeFftOptions& range_fft = {});

  // The next sweep: stamp_s, the NOISY odometry pose T_world_base and the rendered profile.
  std::optional<Frame> next() override;
  double progress() const override;
  double data_seconds() const override { return last_stamp_s_; }
  // Complete once next() has returned std::nullopt.
  const GroundTruth* truth() const override { return &recorder_.truth(); }
  std::string describe() const override { return "sim:" + scene_.path; }
  // sim.level raw with one radar: hands every rendered RadarEcho and the odometry pose reported
  // with it (as odom -> base) to `sink` (octo_server --record); false at the profile level or
  // for several radars (a thesis bag has one radar topic).
  bool attach_recorder(RecordSink* sink) override;

  // Analytic truth, for tests and plots (sensor_index: which radar of the body).
  Iso3 true_T_world_radar(double t_s, int sensor_index = 0) const;
  Vec3 true_v_world_radar_mps(double t_s, int sensor_index = 0) const;
  const Trajectory& trajectory() const { return trajectory_; }
  const RadarMount& true_mount(int sensor_index = 0) const { return rig_.mount(sensor_index); }
  int sensor_count() const { return rig_.sensor_count(); }
  // Frames next() returns in all, every sensor's together.
  int sweep_count() const { return n_sweeps_; }

 private:
  void record_path(double t0_s, double t1_s, int sensor_index);
  RangeProfile render_raw(const std::vector<Echo>& echoes, double t_s, int sensor_index);

  Scene scene_;
  RadarParams params_;
  SimOptions sim_;
  Trajectory trajectory_;
  SensorRig rig_;
  std::mt19937_64 noise_rng_;
  OdometryDrift odometry_;
  TruthRecorder recorder_;
  int n_sweeps_ = 0;
  int next_index_ = 0;
  double last_stamp_s_ = 0.0;
  std::vector<double> sensor_stamp_s_;  // per sensor: stamp of its latest frame, -1 before any
  // Raw level only: per sensor its modulators; the shared decoder and range transform.
  std::vector<RawEchoRenderer> raw_renderers_;
  std::optional<RangeProcessor> range_processor_;
  RadarEcho raw_echo_;
  RecordSink* record_sink_ = nullptr;
};

}  // namespace omni
