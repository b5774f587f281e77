#include "sim/source.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "sim/echo_model.hpp"
#include "sim/profile_render.hpp"

namespace omni {
namespace {

constexpr double kSurfaceCell_m = 0.0125;
constexpr double kSeenThreshold = 4.0;  // echoes above this many noise_v count as seen
// Radar-path sub-samples between sweeps: half the recorder's 1 cm / 1 deg spacing.
constexpr double kPathSubStep_m = 0.005;
constexpr double kPathSubStep_rad = 0.5 * M_PI / 180.0;
// Odometry noise draws from its own stream so that profiles do not depend on it.
constexpr std::uint64_t kOdometrySeedSalt = 0x9E3779B97F4A7C15ull;

const SimOptions& checked(const SimOptions& sim) {
  if (!(sim.sweep_period_s > 0.0)) throw std::invalid_argument("sim.sweep_period_s must be > 0");
  if (sim.noise_v < 0.0) throw std::invalid_argument("sim.noise_v must be >= 0");
  if (sim.level == SimLevel::Raw && sim.receivers != 2) {
    throw std::invalid_argument("sim.level raw renders the RIC60A's two receivers (sim.receivers must be 2)");
  }
  if (sim.receivers != 2 && sim.receivers != 3) {
    throw std::invalid_argument("sim.receivers must be 2 or 3 (got " + std::to_string(sim.receivers) + ")");
  }
  return sim;
}

std::vector<TruthObject> truth_objects(const std::vector<SceneObject>& objects) {
  return {objects.begin(), objects.end()};  // slices off the echo-model extras
}

}  // namespace

SimSource::SimSource(Scene scene, const RadarParams& params, const RadarMount& mapper_mount, const SimOptions& sim,
                     const RangeFftOptions& range_fft)
    : SimSource(std::move(scene), params, std::vector<RadarMount>{mapper_mount}, sim, range_fft) {}

SimSource::SimSource(Scene scene, const RadarParams& params, const std::vector<RadarMount>& mapper_mounts,
                     const SimOptions& sim, const RangeFftOptions& range_fft)
    : scene_(std::move(scene)),
      params_(params),
      sim_(checked(sim)),
      trajectory_(scene_.trajectory),
      rig_(scene_, mapper_mounts, sim_.sweep_period_s, trajectory_.duration_s()),
      noise_rng_(sim.seed),
      odometry_(scene_.odometry_noise, sim.seed ^ kOdometrySeedSalt),
      recorder_(truth_objects(scene_.objects), kSurfaceCell_m),
      sensor_stamp_s_(static_cast<std::size_t>(rig_.sensor_count()), -1.0) {
  n_sweeps_ = rig_.frame_count();
  if (sim_.level == SimLevel::Raw) {
    raw_renderers_.assign(static_cast<std::size_t>(rig_.sensor_count()), RawEchoRenderer(params_, sim_));
    range_processor_.emplace(params_, range_fft);
  }
}

RangeProfile SimSource::render_raw(const std::vector<Echo>& echoes, double t_s, int sensor_index) {
  raw_renderers_[static_cast<std::size_t>(sensor_index)].render(echoes, t_s, noise_rng_, raw_echo_);
  const std::optional<EchoLayout> layout = range_processor_->decoder().accept(raw_echo_);
  if (!layout)
    throw std::logic_error("raw simulation: rendered an echo the decoder rejects: " +
                           range_processor_->decoder().last_rejection());
  RangeProfile profile;
  range_processor_->sweep_profile(raw_echo_, *layout, 0, profile);
  return profile;
}

Iso3 SimSource::true_T_world_radar(double t_s, int sensor_index) const {
  return trajectory_.T_world_base(t_s) * rig_.T_base_radar(sensor_index);
}

Vec3 SimSource::true_v_world_radar_mps(double t_s, int sensor_index) const {
  return radar_velocity_world_mps(trajectory_, rig_.T_base_radar(sensor_index), t_s);
}

void SimSource::record_path(double t0_s, double t1_s, int sensor_index) {
  const Iso3 a = true_T_world_radar(t0_s, sensor_index), b = true_T_world_radar(t1_s, sensor_index);
  const double moved_m = (b.translation() - a.translation()).norm();
  const double turned_rad = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
  const int n = std::max({1, static_cast<int>(std::ceil(moved_m / kPathSubStep_m)),
                          static_cast<int>(std::ceil(turned_rad / kPathSubStep_rad))});
  for (int i = 1; i <= n; ++i) {
    recorder_.add_radar_pose(sensor_index, true_T_world_radar(t0_s + (t1_s - t0_s) * i / n, sensor_index));
  }
}

std::optional<Frame> SimSource::next() {
  if (next_index_ >= n_sweeps_) {
    recorder_.finish();
    return std::nullopt;
  }
  const SweepSlot slot = rig_.slot(next_index_);
  const int sensor = slot.sensor_index;
  const double t_s = slot.t_s;
  const Pose2 true_base = trajectory_.at(t_s);
  const double true_z_m = trajectory_.z_at(t_s);
  const Iso3 T_world_radar = to_iso3(true_base, true_z_m) * rig_.T_base_radar(sensor);
  const std::vector<Echo> echoes =
      scene_echoes(scene_.objects, T_world_radar, true_v_world_radar_mps(t_s, sensor), params_, sim_);

  Frame frame;
  frame.stamp_s = t_s;
  frame.sensor_index = sensor;
  frame.T_world_base = to_iso3(odometry_.next(true_base), true_z_m);
  if (sim_.level == SimLevel::Raw) {
    frame.profile = render_raw(echoes, t_s, sensor);
    if (record_sink_) {
      // The simulator's odometry is the map frame: one identity map -> odom on /tf, as a bag
      // recorded without SLAM correction would carry.
      if (next_index_ == 0) record_sink_->on_map_odom(t_s, Iso3::Identity());
      record_sink_->on_echo(raw_echo_);
      record_sink_->on_odometry(t_s, frame.T_world_base);
    }
  } else {
    frame.profile = render_clean_profile(echoes, params_, sim_);
    add_noise(frame.profile, sim_.noise_v, noise_rng_);
  }

  for (const Echo& e : echoes) {
    if (e.amplitude_v > kSeenThreshold * sim_.noise_v) {
      recorder_.add_seen_surface(Vec3(e.surface_xy.x(), e.surface_xy.y(), e.surface_z_m));
    }
  }
  double& sensor_stamp_s = sensor_stamp_s_[static_cast<std::size_t>(sensor)];
  if (sensor_stamp_s < 0.0) {
    recorder_.add_radar_pose(sensor, T_world_radar);
  } else {
    record_path(sensor_stamp_s, t_s, sensor);
  }
  sensor_stamp_s = t_s;
  last_stamp_s_ = t_s;
  ++next_index_;
  if (next_index_ == n_sweeps_) recorder_.finish();
  return frame;
}

bool SimSource::attach_recorder(RecordSink* sink) {
  if (sim_.level != SimLevel::Raw || rig_.sensor_count() != 1) return false;
  record_sink_ = sink;
  return true;
}

double SimSource::progress() const {
  if (next_index_ >= n_sweeps_) return 1.0;
  return std::clamp(last_stamp_s_ / trajectory_.duration_s(), 0.0, 1.0);
}

}  // namespace omni
