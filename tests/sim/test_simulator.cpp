// Simulator physics: Blackman tone kernel, range peaks, DOA phase, Doppler split, specular walls,
// occlusion, SNR calibration, determinism and odometry drift.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <iostream>

#include "sim/echo_model.hpp"
#include "sim/profile_render.hpp"
#include "sim/source.hpp"

namespace omni {
namespace {

constexpr double kDeg = M_PI / 180.0;

SceneObject point_at(double x, double y, double z, double rcs_m2) {
  SceneObject p;
  p.kind = ObjectKind::Point;
  p.material = "metal";
  p.center_xy = Vec2(x, y);
  p.z_min_m = p.z_max_m = z;
  p.rcs_m2 = rcs_m2;
  return p;
}

SceneObject cylinder_at(double x, double y, double r, const std::string& material) {
  SceneObject c;
  c.kind = ObjectKind::Cylinder;
  c.material = material;
  c.center_xy = Vec2(x, y);
  c.radius_m = r;
  c.z_max_m = 1.0;
  return c;
}

SceneObject wall(Vec2 a, Vec2 b, const std::string& material) {
  SceneObject w;
  w.kind = ObjectKind::Wall;
  w.material = material;
  w.a_xy = a;
  w.b_xy = b;
  w.z_max_m = 2.0;
  return w;
}

Iso3 radar_at(double x, double y, double yaw_deg, bool inverted = false) {
  RadarMount m;
  m.x = x;
  m.y = y;
  m.yaw_deg = yaw_deg;
  m.inverted = inverted;
  return m.T_base_radar();
}

RangeProfile render(const std::vector<SceneObject>& objects, const Iso3& T_world_radar, const Vec3& v_mps,
                    std::uint64_t seed = 7) {
  const SimOptions sim;
  RangeProfile p =
      render_clean_profile(scene_echoes(objects, T_world_radar, v_mps, RadarParams{}, sim), RadarParams{}, sim);
  std::mt19937_64 rng(seed);
  add_noise(p, sim.noise_v, rng);
  return p;
}

// Sub-bin peak position (3-point Gaussian fit) of |v| beyond the crosstalk and body echo.
double peak_bin(const std::vector<cfloat>& v) {
  int best = 20;
  for (int k = 20; k + 1 < static_cast<int>(v.size()); ++k) {
    if (std::abs(v[k]) > std::abs(v[best])) best = k;
  }
  const double a = std::log(std::abs(v[best - 1])), b = std::log(std::abs(v[best])),
               c = std::log(std::abs(v[best + 1]));
  return best + 0.5 * (a - c) / (a - 2.0 * b + c);
}

double doa_phase_at_peak(const RangeProfile& p) {
  const int k = static_cast<int>(std::lround(peak_bin(p.rx1_up)));
  return std::arg(p.rx1_up[k] * std::conj(p.rx2_up[k]));
}

TEST(BlackmanKernel, MatchesCentredDftOfWindowedTone) {
  const int n = 512;
  const double k0 = 100.37;
  double window_sum = 0.0;
  std::vector<std::complex<double>> x(n);
  for (int i = 0; i < n; ++i) {
    const double m = i - n / 2;  // centred time index: the window is 0.42 + 0.5 cos + 0.08 cos
    const double w = 0.42 + 0.5 * std::cos(2 * M_PI * m / n) + 0.08 * std::cos(4 * M_PI * m / n);
    window_sum += w;
    x[i] = w * std::polar(1.0, 2 * M_PI * k0 * m / n);
  }
  for (int k = 92; k <= 108; ++k) {
    std::complex<double> X = 0.0;
    for (int i = 0; i < n; ++i) X += x[i] * std::polar(1.0, -2 * M_PI * k * (i - n / 2) / n);
    X /= window_sum;
    EXPECT_NEAR(X.real(), blackman_kernel(k - k0), 2e-3) << "bin " << k;
    EXPECT_NEAR(std::abs(X), std::abs(blackman_kernel(k - k0)), 2e-3) << "bin " << k;
  }
  // Main lobe: 1 at 0, half power at +-0.82 bins, first nulls at +-3 bins.
  EXPECT_DOUBLE_EQ(blackman_kernel(0.0), 1.0);
  EXPECT_NEAR(blackman_kernel(0.82), std::sqrt(0.5), 0.01);
  EXPECT_NEAR(blackman_kernel(-3.0), 0.0, 1e-12);
  for (double d = -2.95; d < 3.0; d += 0.05) EXPECT_GT(blackman_kernel(d), 0.0) << d;
  EXPECT_LT(std::abs(blackman_kernel(3.5)), 2e-3);
}

TEST(Simulator, PointPeakSitsAtItsRange) {
  const double bin_m = RadarParams{}.range_resolution_m();
  for (const double range_m : {0.7, 1.2345, 2.0, 3.3}) {
    const RangeProfile p = render({point_at(range_m, 0.0, 0.0, 0.01)}, Iso3::Identity(), Vec3::Zero());
    std::vector<cfloat> sum(p.rx1_up.size());
    for (std::size_t k = 0; k < sum.size(); ++k) {
      sum[k] = std::abs(p.rx1_up[k]) + std::abs(p.rx1_down[k]);
    }
    EXPECT_NEAR(peak_bin(sum), range_m / bin_m, 0.25) << range_m;
  }
}

TEST(Simulator, DoaPhaseFollowsAzimuthAndInversion) {
  const RadarParams params;
  for (const double az_deg : {30.0, -30.0}) {
    const double az = az_deg * kDeg;
    const std::vector<SceneObject> target{point_at(1.5 * std::cos(az), 1.5 * std::sin(az), 0.0, 0.5)};
    const double expected = 2 * M_PI * params.rx_spacing_m * std::sin(az) / params.wavelength_m();
    EXPECT_NEAR(doa_phase_at_peak(render(target, Iso3::Identity(), Vec3::Zero())), expected, 0.02);
    EXPECT_NEAR(doa_phase_at_peak(render(target, radar_at(0, 0, 0, true), Vec3::Zero())), -expected, 0.02);
  }
}

TEST(Simulator, MovingRadarSplitsUpAndDownHalves) {
  // Through SimSource: 0.5 m/s towards a point 2 m ahead; the scene's mount override is used.
  Scene scene;
  scene.path = "test";
  scene.objects = {point_at(2.1, 0.0, 0.2, 0.1)};
  scene.trajectory.segments = {{TrajectorySegment::Kind::Straight, 1.0, 0, 0, 0.5, 0}};
  RadarMount mount;
  mount.x = 0.1;
  mount.z = 0.2;
  scene.radar_mount = mount;
  RadarMount ignored;
  ignored.yaw_deg = 180.0;
  SimSource sim(scene, RadarParams{}, ignored, SimOptions{});
  const std::optional<Frame> f = sim.next();
  ASSERT_TRUE(f);
  const RadarParams params;
  const double fd_td = 2 * 0.5 / params.wavelength_m() * params.t_sweep_s / 2;  // ~0.5 bin
  const double up = peak_bin(f->profile.rx1_up), down = peak_bin(f->profile.rx1_down);
  EXPECT_NEAR(0.5 * (down - up), fd_td, 0.05);
  EXPECT_NEAR(0.5 * (down + up), 2.0 / params.range_resolution_m(), 0.1);
}

TEST(Simulator, RadarVelocityIncludesTheLeverArmInTurns) {
  Scene scene;
  scene.trajectory.segments = {{TrajectorySegment::Kind::Turn, 0, 0, 90.0, 0, 30.0}};
  RadarMount mount;
  mount.x = 0.2;
  const SimSource sim(scene, RadarParams{}, mount, SimOptions{});
  const Vec3 v = sim.true_v_world_radar_mps(0.0);
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), 0.2 * 30.0 * kDeg, 1e-12);
}

TEST(EchoModel, WallEchoesOnlyAtItsSpecularPoint) {
  const std::vector<SceneObject> w{wall({-1.0, 1.0}, {1.0, 1.0}, "glass")};
  const SimOptions sim;
  const auto echo_from = [&](double x, double yaw_deg) {
    return object_echo(w[0], radar_at(x, 0.0, yaw_deg), Vec3(0.1, 0.2, 0), RadarParams{}, sim);
  };
  const std::optional<Echo> e = echo_from(0.4, 90.0);
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->range_m, 1.0, 1e-12);
  EXPECT_NEAR((e->surface_xy - Vec2(0.4, 1.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(e->closing_speed_mps, 0.2, 1e-12);
  EXPECT_NEAR(e->azimuth_rad, 0.0, 1e-12);
  EXPECT_TRUE(echo_from(0.99, 60.0));   // seen obliquely at 30 deg: still the foot point
  EXPECT_FALSE(echo_from(1.01, 90.0));  // foot beyond the end
  EXPECT_FALSE(echo_from(0.0, -90.0));  // behind the sensor
}

TEST(EchoModel, BeamRangeAndOcclusion) {
  const SimOptions sim;
  EXPECT_NEAR(beam_gain(50.0 * kDeg, 0.0, sim), std::pow(10.0, -3.0 / 20.0), 1e-12);
  EXPECT_NEAR(beam_gain(0.0, -8.0 * kDeg, sim), std::pow(10.0, -3.0 / 20.0), 1e-12);
  const RadarParams params;
  EXPECT_FALSE(object_echo(point_at(4.1, 0, 0, 1), Iso3::Identity(), Vec3::Zero(), params, sim));
  const std::vector<SceneObject> behind_metal{cylinder_at(1.0, 0, 0.05, "metal"), cylinder_at(2.0, 0, 0.05, "metal")};
  EXPECT_EQ(scene_echoes(behind_metal, Iso3::Identity(), Vec3::Zero(), params, sim).size(), 1u);
  const std::vector<SceneObject> behind_glass{wall({1.0, -1.0}, {1.0, 1.0}, "glass"),
                                              cylinder_at(2.0, 0, 0.05, "metal")};
  const std::vector<Echo> echoes = scene_echoes(behind_glass, Iso3::Identity(), Vec3::Zero(), params, sim);
  ASSERT_EQ(echoes.size(), 2u);
  const double open = object_echo(behind_glass[1], Iso3::Identity(), Vec3::Zero(), params, sim)->amplitude_v;
  EXPECT_NEAR(20 * std::log10(echoes[1].amplitude_v / open), -11.0, 1e-9);
}

TEST(EchoModel, SnrCalibrationAtOneMetre) {
  const SimOptions sim;
  const auto snr_db = [&](const SceneObject& o, double range_m) {
    const Iso3 T = radar_at(-range_m, 0.0, 0.0);
    const RangeProfile p = render({o}, T, Vec3::Zero());
    return 20 * std::log10(std::abs(p.rx1_up[std::lround(peak_bin(p.rx1_up))]) / sim.noise_v);
  };
  const double can = snr_db(cylinder_at(0.033, 0, 0.033, "metal"), 1.0);
  const double glass_1m = snr_db(wall({0, -2}, {0, 2}, "glass"), 1.0);
  const double glass = snr_db(wall({0, -2}, {0, 2}, "glass"), 1.5);
  const double bottle = snr_db(cylinder_at(0.04, 0, 0.04, "plastic"), 1.0);
  std::cout << "SNR dB: can@1m " << can << ", glass@1m " << glass_1m << ", glass@1.5m " << glass << ", bottle@1m "
            << bottle << "\n";
  EXPECT_GT(can, 30.0);
  EXPECT_LT(can, 35.0);
  EXPECT_GT(glass, 20.0);
  EXPECT_GT(bottle, 8.0);
}

TEST(SimSource, SameSeedSameProfilesAndOdometryDrift) {
  Scene scene;
  scene.path = "test";
  scene.objects = {cylinder_at(1.0, 0.6, 0.033, "metal")};
  scene.trajectory.segments = {{TrajectorySegment::Kind::Straight, 2.0, 0, 0, 0.4, 0}};
  scene.odometry_noise = OdometryNoise{0.01, 0.5};
  RadarMount left;
  left.yaw_deg = 90.0;
  SimOptions a, b;
  b.seed = 2;
  SimSource s1(scene, RadarParams{}, left, a), s2(scene, RadarParams{}, left, a), s3(scene, RadarParams{}, left, b);
  double max_drift_m = 0.0;
  ASSERT_EQ(s1.sweep_count(), 501);  // t = 0, 0.01, ..., 5.0 s
  for (int i = 0; i < s1.sweep_count(); ++i) {
    const auto f1 = s1.next(), f2 = s2.next(), f3 = s3.next();
    ASSERT_TRUE(f1 && f2 && f3);
    EXPECT_EQ(f1->profile.rx2_down, f2->profile.rx2_down);
    EXPECT_NE(f1->profile.rx2_down, f3->profile.rx2_down);
    EXPECT_TRUE(f1->T_world_base.isApprox(f2->T_world_base));
    const Vec3 truth = to_iso3(s1.trajectory().at(f1->stamp_s)).translation();
    max_drift_m = std::max(max_drift_m, (f1->T_world_base.translation() - truth).norm());
  }
  EXPECT_FALSE(s1.next());
  EXPECT_DOUBLE_EQ(s1.data_seconds(), 5.0);
  EXPECT_GT(max_drift_m, 1e-4);  // 2 m at 1 cm/m and 0.5 deg/m: drift of order a centimetre
  EXPECT_LT(max_drift_m, 0.1);
}

}  // namespace
}  // namespace omni
