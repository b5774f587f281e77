// Several radars on one body (schedule, own mounts, truth of every sensor), the 3D ground
// truth, and backward compatibility: the level scenes render bit for bit as before.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <stdexcept>
#include <utility>

#include "sim/echo_model.hpp"
#include "sim/profile_render.hpp"
#include "sim/scene.hpp"
#include "sim/source.hpp"

namespace omni {
namespace {

std::string source_path(const std::string& relative) {
  return std::string(OMNI_SOURCE_DIR) + "/" + relative;
}

Scene two_radar_scene() {
  return parse_scene_text(R"(
objects:
  - {type: cylinder, x: 1.0, y: 1.2, radius_m: 0.04, z_max_m: 2.0, material: metal}
  - {type: point, x: 2.0, y: 1.0, z: 1.5, rcs_m2: 0.02}
trajectory:
  start: {z: 1.0}
  segments:
    - {type: straight, length_m: 1.0, speed_mps: 0.5, climb_mps: 0.2}
radar_mounts:
  - {y: 0.05, z: 0.2, yaw_deg: 90, pitch_deg: 5}
  - {y: 0.05, z: -0.2, yaw_deg: 90, pitch_deg: -5}
)",
                          "two.yaml");
}

TEST(TwoSensors, FramesAlternateWithTheirOwnMounts) {
  SimOptions sim;
  sim.noise_v = 0.0;
  const RadarParams params;
  RadarMount belief_0, belief_1;  // the mapper's (wrong) belief: the scene's mounts win
  belief_1.yaw_deg = -90.0;
  const Scene scene = two_radar_scene();
  SimSource source(scene, params, {belief_0, belief_1}, sim);
  ASSERT_EQ(source.sensor_count(), 2);
  EXPECT_DOUBLE_EQ(source.true_mount(1).z, -0.2);
  EXPECT_DOUBLE_EQ(source.true_mount(0).pitch_deg, 5.0);
  // 2 s at 0.01 s: sensor 0 sweeps at 0, 0.01, ..., 2.0 (201), sensor 1 at 0.005, ..., 1.995.
  EXPECT_EQ(source.sweep_count(), 201 + 200);
  int n = 0;
  std::map<int, int> per_sensor;
  double last_stamp_s = -1.0;
  while (std::optional<Frame> f = source.next()) {
    EXPECT_EQ(f->sensor_index, n % 2);
    EXPECT_NEAR(f->stamp_s, 0.005 * n, 1e-12);
    EXPECT_GT(f->stamp_s, last_stamp_s);
    last_stamp_s = f->stamp_s;
    ++per_sensor[f->sensor_index];
    // The reported body pose is the full 3D truth (no odometry noise in this scene).
    EXPECT_TRUE(f->T_world_base.isApprox(source.trajectory().T_world_base(f->stamp_s), 1e-12));
    EXPECT_NEAR(f->T_world_base.translation().z(), 1.0 + 0.2 * f->stamp_s, 1e-12);
    EXPECT_DOUBLE_EQ(source.true_v_world_radar_mps(f->stamp_s, f->sensor_index).z(), 0.2);
    // The profile is that of this sensor's own true pose.
    const Iso3 T_world_radar = source.true_T_world_radar(f->stamp_s, f->sensor_index);
    EXPECT_TRUE(T_world_radar.isApprox(f->T_world_base * source.true_mount(f->sensor_index).T_base_radar(), 1e-12));
    const RangeProfile expected =
        render_clean_profile(scene_echoes(scene.objects, T_world_radar,
                                          source.true_v_world_radar_mps(f->stamp_s, f->sensor_index), params, sim),
                             params, sim);
    EXPECT_EQ(f->profile.rx1_up, expected.rx1_up) << "frame " << n;
    EXPECT_EQ(f->profile.rx2_down, expected.rx2_down) << "frame " << n;
    ++n;
  }
  EXPECT_EQ(n, source.sweep_count());
  EXPECT_EQ(per_sensor[0], 201);
  EXPECT_EQ(per_sensor[1], 200);
}

TEST(TwoSensors, TruthCoversBothSensors) {
  SimSource source(two_radar_scene(), RadarParams{}, {RadarMount{}, RadarMount{}}, SimOptions{});
  while (source.next()) {
  }
  const GroundTruth& truth = *source.truth();
  ASSERT_EQ(truth.radar_paths.size(), 2u);
  ASSERT_EQ(truth.radar_paths[0].size(), truth.radar_path.size());
  for (std::size_t i = 0; i < truth.radar_path.size(); ++i) {
    EXPECT_TRUE(truth.radar_paths[0][i].matrix() == truth.radar_path[i].matrix());
  }
  for (int s = 0; s < 2; ++s) {
    const std::vector<Iso3>& path = truth.radar_paths[static_cast<std::size_t>(s)];
    ASSERT_GE(path.size(), 100u);  // 1 m of travel, a pose at least every centimetre
    EXPECT_TRUE(path.front().isApprox(source.true_T_world_radar(0.005 * s, s), 1e-12));
    EXPECT_TRUE(path.back().isApprox(source.true_T_world_radar(s == 0 ? 2.0 : 1.995, s), 1e-12));
    for (std::size_t i = 1; i < path.size(); ++i) {
      EXPECT_LE((path[i].translation() - path[i - 1].translation()).norm(), 0.01 + 1e-9);
    }
  }
  // Seen points are on the objects, in 3D: the pole's at the radars' heights, the point itself.
  ASSERT_FALSE(truth.seen_surface_xyz.empty());
  bool saw_point = false;
  for (const Vec3& p : truth.seen_surface_xyz) {
    EXPECT_LT(std::min(distance_to_surface_xyz(truth.objects[0], p), distance_to_surface_xyz(truth.objects[1], p)),
              1e-9);
    if (distance_to_surface_xyz(truth.objects[0], p) < 1e-9) {
      EXPECT_GE(p.z(), 0.8 - 1e-9);  // lower radar at the start
      EXPECT_LE(p.z(), 1.6 + 1e-9);  // upper radar at the end
    }
    saw_point = saw_point || (p - Vec3(2.0, 1.0, 1.5)).norm() < 1e-9;
  }
  EXPECT_TRUE(saw_point);
  EXPECT_GE(truth.seen_surface_xyz.size(), truth.seen_surface_xy.size());
}

TEST(TwoSensors, MountOverridesAndMismatches) {
  Scene scene = two_radar_scene();
  try {
    SimSource(scene, RadarParams{}, RadarMount{}, SimOptions{});
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find("two: radar_mounts: lists 2 radars but the configuration describes 1"),
              std::string::npos)
        << e.what();
  }
  // A single scene radar_mount replaces sensor 0 only.
  scene.radar_mounts.clear();
  RadarMount only_0;
  only_0.z = 0.7;
  scene.radar_mount = only_0;
  RadarMount belief_1;
  belief_1.yaw_deg = -90.0;
  const SimSource source(scene, RadarParams{}, {RadarMount{}, belief_1}, SimOptions{});
  EXPECT_DOUBLE_EQ(source.true_mount(0).z, 0.7);
  EXPECT_DOUBLE_EQ(source.true_mount(1).yaw_deg, -90.0);
}

TEST(SensorRig, ThreeRadarsTakeTurns) {
  Scene scene;
  const SensorRig rig(scene, {RadarMount{}, RadarMount{}, RadarMount{}}, 0.01, 0.02);
  ASSERT_EQ(rig.frame_count(), 7);  // sensor 0 at 0, 0.01, 0.02; 1 and 2 twice each
  const double third = 0.01 / 3;
  const std::vector<std::pair<int, double>> expected{
      {0, 0.0}, {1, third}, {2, 2 * third}, {0, 0.01}, {1, 0.01 + third}, {2, 0.01 + 2 * third}, {0, 0.02}};
  for (int j = 0; j < rig.frame_count(); ++j) {
    EXPECT_EQ(rig.slot(j).sensor_index, expected[static_cast<std::size_t>(j)].first);
    EXPECT_NEAR(rig.slot(j).t_s, expected[static_cast<std::size_t>(j)].second, 1e-15);
  }
  EXPECT_THROW(rig.slot(7), std::out_of_range);
  EXPECT_THROW(SensorRig(scene, {}, 0.01, 1.0), std::invalid_argument);
}

// FNV-1a over raw bytes: any change of any bit of the rendered data changes it.
struct Fnv1a {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* data, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
};

struct RenderDigest {
  int frames = 0;
  std::uint64_t profile = 0, rx1 = 0, pose = 0;
  std::size_t seen = 0, path = 0;
};

RenderDigest digest(const std::string& scene_name) {
  RadarMount left;  // config/default.yaml's mount
  left.y = 0.10;
  left.z = 0.20;
  left.yaw_deg = 90.0;
  SimSource sim(load_scene(source_path("config/scenes/" + scene_name + ".yaml")), RadarParams{}, left, SimOptions{});
  Fnv1a profile, rx1, pose;
  RenderDigest d;
  while (std::optional<Frame> f = sim.next()) {
    ++d.frames;
    const RangeProfile& p = f->profile;
    for (const auto* v : {&p.rx1_up, &p.rx2_up, &p.rx1_down, &p.rx2_down}) {
      profile.add(v->data(), v->size() * sizeof(cfloat));
    }
    for (const auto* v : {&p.rx1_up, &p.rx1_down}) rx1.add(v->data(), v->size() * sizeof(cfloat));
    pose.add(&f->stamp_s, sizeof f->stamp_s);
    pose.add(f->T_world_base.matrix().data(), 16 * sizeof(double));
  }
  d.profile = profile.h;
  d.rx1 = rx1.h;
  d.pose = pose.h;
  d.seen = sim.truth()->seen_surface_xy.size();
  d.path = sim.truth()->radar_path.size();
  return d;
}

// Digests of the simulator before the 3D work (commit 5951b6f, GCC / libstdc++ on x86-64),
// with default SimOptions and RadarParams: level scenes must render bit for bit as they did.
TEST(BackwardCompatibility, LevelScenesRenderAsBefore) {
  const RenderDigest cans = digest("side_cans");
  EXPECT_EQ(cans.frames, 2001);
  EXPECT_EQ(cans.profile, 0xf9eae43a38373dbaull);
  EXPECT_EQ(cans.pose, 0xef1a08ec3c22f464ull);
  EXPECT_EQ(cans.seen, 345u);
  EXPECT_EQ(cans.path, 473u);
  const RenderDigest corridor = digest("corridor_glass");  // turns, arcs, odometry drift
  EXPECT_EQ(corridor.frames, 3047);
  EXPECT_EQ(corridor.profile, 0x84ead59eb47c7be8ull);
  EXPECT_EQ(corridor.pose, 0xa57bbc6b7eff0cb0ull);
  EXPECT_EQ(corridor.seen, 390u);
  EXPECT_EQ(corridor.path, 777u);
  // The chair legs lie below the radar: Rx2 now carries the exact 3D direction cosine
  // sin(az) cos(el) instead of sin(az) (a change below the noise); Rx1 and poses are unchanged.
  const RenderDigest chair = digest("office_chair");
  EXPECT_EQ(chair.frames, 2401);
  EXPECT_EQ(chair.rx1, 0x70ef192e17d7fca6ull);
  EXPECT_EQ(chair.pose, 0x2e15822995d3994bull);
  EXPECT_EQ(chair.seen, 272u);
  EXPECT_EQ(chair.path, 601u);
}

TEST(GroundTruth3d, DistanceToTheSolid) {
  TruthObject pole;
  pole.kind = ObjectKind::Cylinder;
  pole.center_xy = Vec2(1.0, 0.0);
  pole.radius_m = 0.1;
  pole.z_min_m = 0.5;
  pole.z_max_m = 2.0;
  EXPECT_DOUBLE_EQ(distance_to_surface_xyz(pole, Vec3(1.0, 0.05, 1.0)), 0.0);  // inside
  EXPECT_NEAR(distance_to_surface_xyz(pole, Vec3(1.5, 0.0, 1.0)), 0.4, 1e-12);
  EXPECT_NEAR(distance_to_surface_xyz(pole, Vec3(1.0, 0.0, 2.3)), 0.3, 1e-12);  // above the top
  EXPECT_NEAR(distance_to_surface_xyz(pole, Vec3(1.4, 0.0, 0.1)), 0.5, 1e-12);  // below, beside
  TruthObject point;
  point.kind = ObjectKind::Point;
  point.center_xy = Vec2(0.0, 0.0);
  point.z_min_m = point.z_max_m = 1.0;
  EXPECT_NEAR(distance_to_surface_xyz(point, Vec3(0.0, 0.3, 1.4)), 0.5, 1e-12);
}

}  // namespace
}  // namespace omni
