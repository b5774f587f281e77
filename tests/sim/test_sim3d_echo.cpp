// 3D echoes: elevation of points above / below the radar, pitched and inverted radars, poles
// seen from their side and from above, and the third receiver's elevation phase.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>

#include "sim/echo_model.hpp"
#include "sim/profile_render.hpp"
#include "sim/source.hpp"

namespace omni {
namespace {

constexpr double kDeg = M_PI / 180.0;

SceneObject point_at(const Vec3& p, double rcs_m2 = 0.05) {
  SceneObject o;
  o.kind = ObjectKind::Point;
  o.material = "metal";
  o.center_xy = p.head<2>();
  o.z_min_m = o.z_max_m = p.z();
  o.rcs_m2 = rcs_m2;
  return o;
}

SceneObject pole_at(double x, double y, double z_max_m) {
  SceneObject o;
  o.kind = ObjectKind::Cylinder;
  o.material = "metal";
  o.center_xy = Vec2(x, y);
  o.radius_m = 0.04;
  o.z_max_m = z_max_m;
  return o;
}

// T_world_radar of a radar at `p` with the given mount angles (a level body at the origin).
Iso3 radar_pose(const Vec3& p, double yaw_deg, double pitch_deg, bool inverted = false) {
  RadarMount m;
  m.x = p.x();
  m.y = p.y();
  m.z = p.z();
  m.yaw_deg = yaw_deg;
  m.pitch_deg = pitch_deg;
  m.inverted = inverted;
  return m.T_base_radar();
}

TEST(EchoModel3d, PointsAboveAndBelowAreAttenuatedByTheElevationBeam) {
  const SimOptions sim;
  const RadarParams params;
  const double range_m = 2.0;
  const Iso3 T_world_radar = radar_pose({0, 0, 1.0}, 0, 0);
  const double boresight =
      object_echo(point_at(Vec3(range_m, 0, 1.0)), T_world_radar, Vec3::Zero(), params, sim)->amplitude_v;
  for (const double el_deg : {8.0, -8.0, 4.0, 12.0}) {
    SCOPED_TRACE(el_deg);
    const double el = el_deg * kDeg;
    const Vec3 p(range_m * std::cos(el), 0.0, 1.0 + range_m * std::sin(el));
    const std::optional<Echo> e = object_echo(point_at(p), T_world_radar, Vec3::Zero(), params, sim);
    ASSERT_TRUE(e);
    EXPECT_NEAR(e->elevation_rad, el, 1e-12);  // positive above the radar
    EXPECT_NEAR(e->range_m, range_m, 1e-12);
    EXPECT_NEAR(e->amplitude_v / boresight, std::pow(10.0, -3.0 / 20.0 * std::pow(el_deg / 8.0, 2)), 1e-12);
  }
  // At the 3 dB elevation the two-way amplitude is down by exactly 3 dB.
  const Vec3 p8(range_m * std::cos(8 * kDeg), 0.0, 1.0 + range_m * std::sin(8 * kDeg));
  const double at_3db = object_echo(point_at(p8), T_world_radar, Vec3::Zero(), params, sim)->amplitude_v;
  EXPECT_NEAR(20 * std::log10(at_3db / boresight), -3.0, 1e-9);
}

TEST(EchoModel3d, PitchedRadarSeesAPoleAtItsOwnHeight) {
  const SimOptions sim;
  const RadarParams params;
  const SceneObject pole = pole_at(0.0, 2.0, 3.0);
  const Vec3 o(0.0, 0.0, 1.2);
  const std::optional<Echo> level = object_echo(pole, radar_pose(o, 90, 0), Vec3::Zero(), params, sim);
  ASSERT_TRUE(level);
  for (const double pitch_deg : {10.0, -6.0}) {
    SCOPED_TRACE(pitch_deg);
    const std::optional<Echo> e = object_echo(pole, radar_pose(o, 90, pitch_deg), Vec3::Zero(), params, sim);
    ASSERT_TRUE(e);
    EXPECT_NEAR(e->surface_z_m, 1.2, 1e-12);  // specular: horizontal ray
    EXPECT_NEAR(e->range_m, level->range_m, 1e-12);
    EXPECT_NEAR(e->elevation_rad, pitch_deg * kDeg, 1e-12);  // pitched down: seen above boresight
    EXPECT_NEAR(e->amplitude_v / level->amplitude_v, beam_gain(0.0, pitch_deg * kDeg, sim), 1e-12);
  }
  // Upside down: the sensor's +z points at the floor, so the elevation changes sign.
  const std::optional<Echo> inv = object_echo(pole, radar_pose(o, 90, 10, true), Vec3::Zero(), params, sim);
  ASSERT_TRUE(inv);
  EXPECT_NEAR(inv->elevation_rad, -10.0 * kDeg, 1e-12);
}

TEST(EchoModel3d, RadarAboveAPoleSeesItsTopEdge) {
  const SimOptions sim;
  const std::optional<Echo> e =
      object_echo(pole_at(0.0, 1.5, 1.0), radar_pose({0, 0, 1.6}, 90, 0), Vec3::Zero(), RadarParams{}, sim);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->surface_z_m, 1.0, 1e-12);
  EXPECT_NEAR(e->range_m, std::hypot(1.46, 0.6), 1e-12);
  EXPECT_NEAR(e->elevation_rad, -std::atan2(0.6, 1.46), 1e-12);
  // Looking straight down, the edge lies 68 deg off the fan beam's plane: no usable echo.
  const std::optional<Echo> down =
      object_echo(pole_at(0.0, 1.5, 1.0), radar_pose({0, 0, 1.6}, 90, 90), Vec3::Zero(), RadarParams{}, sim);
  ASSERT_TRUE(down);
  EXPECT_NEAR(down->elevation_rad, std::atan2(1.46, 0.6), 1e-9);
  EXPECT_LT(down->amplitude_v, 1e-9 * e->amplitude_v);
}

// Phase of S1 conj(S_other) at the strongest bin beyond the crosstalk.
double phase_at_peak(const std::vector<cfloat>& s1, const std::vector<cfloat>& other) {
  std::size_t best = 20;
  for (std::size_t k = 20; k < s1.size(); ++k) {
    if (std::abs(s1[k]) > std::abs(s1[best])) best = k;
  }
  return std::arg(s1[best] * std::conj(other[best]));
}

TEST(Receivers, ThirdReceiverMeasuresElevation) {
  const RadarParams params;
  SimOptions sim;
  sim.receivers = 3;
  const double two_pi_d_over_lambda = 2 * M_PI * params.rx_spacing_m / params.wavelength_m();
  for (const double el_deg : {20.0, -20.0}) {
    for (const double az_deg : {0.0, 30.0}) {
      SCOPED_TRACE(testing::Message() << "el " << el_deg << " az " << az_deg);
      const double el = el_deg * kDeg, az = az_deg * kDeg;
      const Vec3 p = 1.8 * Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
      const std::vector<Echo> echoes = scene_echoes({point_at(p, 0.5)}, Iso3::Identity(), Vec3::Zero(), params, sim);
      ASSERT_EQ(echoes.size(), 1u);
      // Noiseless: the tone kernel is real, so the phase at the peak is the DOA phase itself.
      const RangeProfile clean = render_clean_profile(echoes, params, sim);
      ASSERT_EQ(clean.rx3_up.size(), clean.rx1_up.size());
      ASSERT_EQ(clean.rx3_down.size(), clean.rx1_down.size());
      const double el_phase = two_pi_d_over_lambda * std::sin(el);
      EXPECT_NEAR(phase_at_peak(clean.rx1_up, clean.rx3_up), el_phase, 1e-5);
      EXPECT_NEAR(phase_at_peak(clean.rx1_down, clean.rx3_down), el_phase, 1e-5);
      // Rx2 measures the direction cosine along +y: sin(az) cos(el).
      EXPECT_NEAR(phase_at_peak(clean.rx1_up, clean.rx2_up), two_pi_d_over_lambda * std::sin(az) * std::cos(el), 1e-5);
      // With noise (the target is 19 dB down the elevation beam, about 20 dB above the noise)
      // the elevation phase keeps its sign: positive towards the sensor's +z.
      RangeProfile noisy = clean;
      std::mt19937_64 rng(3);
      add_noise(noisy, sim.noise_v, rng);
      const double noisy_phase = phase_at_peak(noisy.rx1_up, noisy.rx3_up);
      EXPECT_NEAR(noisy_phase, el_phase, 0.15);
      EXPECT_EQ(noisy_phase > 0.0, el_deg > 0.0);
    }
  }
}

TEST(Receivers, TwoReceiverProfilesAreUnchangedByTheThird) {
  const RadarParams params;
  SimOptions two, three;
  three.receivers = 3;
  const std::vector<Echo> echoes = scene_echoes({point_at({1.2, 0.3, 0.2}), pole_at(2.0, -0.5, 1.0)}, Iso3::Identity(),
                                                Vec3(0.2, 0, 0), params, two);
  RangeProfile a = render_clean_profile(echoes, params, two);
  RangeProfile b = render_clean_profile(echoes, params, three);
  std::mt19937_64 rng_a(5), rng_b(5);
  add_noise(a, two.noise_v, rng_a);
  add_noise(b, three.noise_v, rng_b);
  EXPECT_TRUE(a.rx3_up.empty() && a.rx3_down.empty());
  EXPECT_EQ(a.rx1_up, b.rx1_up);
  EXPECT_EQ(a.rx2_up, b.rx2_up);
  EXPECT_EQ(a.rx1_down, b.rx1_down);
  EXPECT_EQ(a.rx2_down, b.rx2_down);
  Scene scene;
  TrajectorySegment hover;
  hover.kind = TrajectorySegment::Kind::Hover;
  hover.duration_s = 1.0;
  scene.trajectory.segments = {hover};
  SimOptions four;
  four.receivers = 4;
  EXPECT_THROW(SimSource(scene, params, RadarMount{}, four), std::invalid_argument);
}

}  // namespace
}  // namespace omni
