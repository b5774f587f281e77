// Scene files: the shipped scenes load and simulate; bad files fail naming file and key path.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "radar_io/core/ground_truth.hpp"
#include "sim/scene.hpp"
#include "sim/source.hpp"

namespace omni {
namespace {

std::string scene_path(const std::string& name) {
  return std::string(OMNI_SOURCE_DIR) + "/config/scenes/" + name + ".yaml";
}

const char* kGood = R"(
name: tiny
objects:
  - {type: cylinder, name: can, x: 1.0, y: 0.6, radius_m: 0.033, z_max_m: 0.6}
  - {type: wall, from: [0.0, 1.5], to: [4.0, 1.5], z_min_m: 0, z_max_m: 2.0, material: glass}
  - {type: point, name: p, x: 2.0, y: 1.0, z: 0.2, rcs_m2: 0.01}
trajectory:
  segments:
    - {type: straight, length_m: 1.0, speed_mps: 0.2}
radar_mount: {z: 0.2, yaw_deg: 90, inverted: true}
)";

// The message of the SceneError thrown by parsing `text` under the name "bad.yaml".
std::string error_of(const std::string& text) {
  try {
    parse_scene_text(text, "bad.yaml");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(Scene, ParsesAllObjectKindsWithDefaults) {
  const Scene s = parse_scene_text(kGood, "good.yaml");
  EXPECT_EQ(s.name, "tiny");
  ASSERT_EQ(s.objects.size(), 3u);
  EXPECT_EQ(s.objects[0].kind, ObjectKind::Cylinder);
  EXPECT_EQ(s.objects[0].material, "metal");
  EXPECT_DOUBLE_EQ(s.objects[0].z_min_m, 0.0);
  EXPECT_EQ(s.objects[1].kind, ObjectKind::Wall);
  EXPECT_EQ(s.objects[1].name, "wall_1");
  EXPECT_DOUBLE_EQ(s.objects[1].b_xy.x(), 4.0);
  EXPECT_EQ(s.objects[2].kind, ObjectKind::Point);
  EXPECT_DOUBLE_EQ(s.objects[2].z_max_m, 0.2);
  EXPECT_DOUBLE_EQ(s.objects[2].rcs_m2, 0.01);
  ASSERT_TRUE(s.radar_mount.has_value());
  EXPECT_TRUE(s.radar_mount->inverted);
  EXPECT_DOUBLE_EQ(s.radar_mount->yaw_deg, 90.0);
  EXPECT_FALSE(s.odometry_noise.has_value());
}

TEST(Scene, RejectsBadValuesNamingTheKeyPath) {
  EXPECT_EQ(error_of(replaced(kGood, "radius_m: 0.033", "radius_m: -0.1")),
            "bad.yaml: objects[0].radius_m: must be > 0 (got -0.1)");
  EXPECT_NE(error_of(replaced(kGood, "name: can,", "name: can, colour: red,"))
                .find("bad.yaml: objects[0].colour: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kGood, "material: glass", "material: unobtainium"))
                .find("bad.yaml: objects[1].material: unknown material 'unobtainium'"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kGood, "length_m: 1.0", "length_m: 0"))
                .find("bad.yaml: trajectory.segments[0].length_m: must be > 0"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kGood, "    - {type: straight, length_m: 1.0, speed_mps: 0.2}", "    []"))
                .find("bad.yaml: trajectory.segments: must be a non-empty list"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kGood, "z: 0.2, rcs_m2", "z: high, rcs_m2"))
                .find("bad.yaml: objects[2].z: expected a finite number (got 'high')"),
            std::string::npos);
  EXPECT_NE(
      error_of(replaced(kGood, "rcs_m2: 0.01", "radius_m: 0.01")).find("bad.yaml: objects[2].radius_m: unknown key"),
      std::string::npos);
  EXPECT_NE(error_of(replaced(kGood, "inverted: true", "inverted: sometimes"))
                .find("bad.yaml: radar_mount.inverted: expected true or false"),
            std::string::npos);
  EXPECT_NE(
      error_of(replaced(kGood, "type: wall", "type: window")).find("bad.yaml: objects[1].type: unknown object type"),
      std::string::npos);
  EXPECT_NE(error_of(replaced(kGood, "trajectory:", "trajectori:")).find("bad.yaml: trajectori"), std::string::npos);
  EXPECT_NE(error_of("objects: []\n").find("bad.yaml: trajectory: missing required key"), std::string::npos);
  EXPECT_NE(error_of("objects: [\n").find("bad.yaml: (root): YAML syntax error"), std::string::npos);
}

TEST(Scene, LoadFileErrorsNameTheFile) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("omni_test_bad_scene_" + std::to_string(::getpid()) + ".yaml"))
          .string();
  {
    std::ofstream out(path);
    out << replaced(kGood, "z_max_m: 0.6", "z_max_m: -1");
  }
  try {
    load_scene(path);
    FAIL() << "no error";
  } catch (const SceneError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": objects[0].z_max_m: must be > z_min_m (got -1 <= 0)");
  }
  std::filesystem::remove(path);
  EXPECT_THROW(load_scene(path), SceneError);
}

TEST(Scene, ShippedScenesLoadAndSimulate) {
  for (const std::string name : {"side_cans", "corridor_glass", "office_chair"}) {
    SCOPED_TRACE(name);
    const Scene scene = load_scene(scene_path(name));
    EXPECT_EQ(scene.name, name);
    EXPECT_EQ(scene.path, scene_path(name));
    EXPECT_GE(scene.objects.size(), 5u);
    RadarMount left;
    left.z = 0.1;
    left.yaw_deg = 90.0;
    SimSource sim(scene, RadarParams{}, left, SimOptions{});
    EXPECT_EQ(sim.describe(), "sim:" + scene_path(name));
    int frames = 0;
    while (sim.next()) ++frames;
    EXPECT_EQ(frames, sim.sweep_count());
    EXPECT_DOUBLE_EQ(sim.progress(), 1.0);
    const GroundTruth& truth = *sim.truth();
    EXPECT_EQ(truth.objects.size(), scene.objects.size());
    EXPECT_GT(truth.seen_surface_xy.size(), 20u);
    ASSERT_GE(truth.radar_path.size(), 2u);
    for (std::size_t i = 1; i < truth.radar_path.size(); ++i) {
      const Iso3& a = truth.radar_path[i - 1];
      const Iso3& b = truth.radar_path[i];
      EXPECT_LE((b.translation() - a.translation()).norm(), 0.01 + 1e-9);
      EXPECT_LE(Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle(), M_PI / 180.0 + 1e-9);
    }
    // Every seen point lies on some object's surface.
    for (const Vec2& p : truth.seen_surface_xy) {
      double nearest_m = 1e9;
      for (const TruthObject& o : truth.objects) {
        nearest_m = std::min(nearest_m, distance_to_surface_xy(o, p));
      }
      EXPECT_LT(nearest_m, 1e-6);
    }
  }
}

TEST(GroundTruth, DistanceToSurface) {
  TruthObject can;
  can.kind = ObjectKind::Cylinder;
  can.center_xy = Vec2(1.0, 1.0);
  can.radius_m = 0.1;
  EXPECT_NEAR(distance_to_surface_xy(can, Vec2(1.5, 1.0)), 0.4, 1e-12);
  EXPECT_DOUBLE_EQ(distance_to_surface_xy(can, Vec2(1.05, 1.0)), 0.0);
  TruthObject wall;
  wall.kind = ObjectKind::Wall;
  wall.a_xy = Vec2(0.0, 2.0);
  wall.b_xy = Vec2(4.0, 2.0);
  EXPECT_NEAR(distance_to_surface_xy(wall, Vec2(1.0, 0.5)), 1.5, 1e-12);
  EXPECT_NEAR(distance_to_surface_xy(wall, Vec2(7.0, 6.0)), 5.0, 1e-12);
  TruthObject point;
  point.center_xy = Vec2(0.0, 0.0);
  EXPECT_NEAR(distance_to_surface_xy(point, Vec2(3.0, 4.0)), 5.0, 1e-12);
}

}  // namespace
}  // namespace omni
