#include "radar_io/sim_source.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "radar_io/echo_model.hpp"
#include "radar_io/profile_render.hpp"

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
  if (sim.level != SimLevel::Profile) {
    throw std::invalid_argument("sim.level: the simulator renders range profiles only");
  }
  return sim;
}

std::vector<TruthObject> truth_objects(const std::vector<SceneObject>& objects) {
  return {objects.begin(), objects.end()};  // slices off the echo-model extras
}

}  // namespace

SimSource::SimSource(Scene scene, const RadarParams& params, const RadarMount& mapper_mount,
                     const SimOptions& sim)
    : scene_(std::move(scene)),
      params_(params),
      sim_(checked(sim)),
      true_mount_(scene_.radar_mount.value_or(mapper_mount)),
      T_base_radar_(true_mount_.T_base_radar()),
      trajectory_(scene_.trajectory),
      noise_rng_(sim.seed),
      odometry_(scene_.odometry_noise, sim.seed ^ kOdometrySeedSalt),
      recorder_(truth_objects(scene_.objects), kSurfaceCell_m) {
  n_sweeps_ = static_cast<int>(std::floor(trajectory_.duration_s() / sim_.sweep_period_s + 1e-9)) + 1;
}

Iso3 SimSource::true_T_world_radar(double t_s) const {
  return to_iso3(trajectory_.at(t_s)) * T_base_radar_;
}

Vec3 SimSource::true_v_world_radar_mps(double t_s) const {
  const Twist2 v = trajectory_.velocity_at(t_s);
  const Vec3 lever_world = to_iso3(trajectory_.at(t_s)).linear() * T_base_radar_.translation();
  // v_radar = v_base + omega z x lever
  return Vec3(v.vx_mps - v.yaw_rate_rps * lever_world.y(),
              v.vy_mps + v.yaw_rate_rps * lever_world.x(), 0.0);
}

void SimSource::record_path(double t0_s, double t1_s) {
  const Iso3 a = true_T_world_radar(t0_s), b = true_T_world_radar(t1_s);
  const double moved_m = (b.translation() - a.translation()).norm();
  const double turned_rad = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
  const int n = std::max({1, static_cast<int>(std::ceil(moved_m / kPathSubStep_m)),
                          static_cast<int>(std::ceil(turned_rad / kPathSubStep_rad))});
  for (int i = 1; i <= n; ++i) {
    recorder_.add_radar_pose(true_T_world_radar(t0_s + (t1_s - t0_s) * i / n));
  }
}

std::optional<Frame> SimSource::next() {
  if (next_index_ >= n_sweeps_) {
    recorder_.finish();
    return std::nullopt;
  }
  const double t_s = next_index_ * sim_.sweep_period_s;
  const Pose2 true_base = trajectory_.at(t_s);
  const Iso3 T_world_radar = to_iso3(true_base) * T_base_radar_;
  const std::vector<Echo> echoes =
      scene_echoes(scene_.objects, T_world_radar, true_v_world_radar_mps(t_s), params_, sim_);

  Frame frame;
  frame.stamp_s = t_s;
  frame.T_world_base = to_iso3(odometry_.next(true_base));
  frame.profile = render_clean_profile(echoes, params_, sim_);
  add_noise(frame.profile, sim_.noise_v, noise_rng_);

  for (const Echo& e : echoes) {
    if (e.amplitude_v > kSeenThreshold * sim_.noise_v) recorder_.add_seen_surface(e.surface_xy);
  }
  if (next_index_ == 0) {
    recorder_.add_radar_pose(T_world_radar);
  } else {
    record_path(last_stamp_s_, t_s);
  }
  last_stamp_s_ = t_s;
  ++next_index_;
  if (next_index_ == n_sweeps_) recorder_.finish();
  return frame;
}

double SimSource::progress() const {
  if (next_index_ >= n_sweeps_) return 1.0;
  return std::clamp(last_stamp_s_ / trajectory_.duration_s(), 0.0, 1.0);
}

}  // namespace omni
