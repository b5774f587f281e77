// The shipped drone demos: config/demo_drone.yaml and config/demo_two_sensor.yaml load, their
// scenes render, and the objects are in view as the demos describe.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <set>

#include "octo_server/config/loader.hpp"
#include "octo_server/run/source_factory.hpp"
#include "sim/echo_model.hpp"
#include "sim/source.hpp"

namespace omni {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string source_path(const std::string& relative) {
  return std::string(OMNI_SOURCE_DIR) + "/" + relative;
}

std::unique_ptr<SimSource> open_sim(const AppConfig& config) {
  std::unique_ptr<Source> source = open_source(config.source_uri, config);
  auto* sim = dynamic_cast<SimSource*>(source.get());
  if (!sim) return nullptr;
  source.release();
  return std::unique_ptr<SimSource>(sim);
}

// Every object has seen points on it (in 3D), and every seen point lies on an object.
std::vector<int> seen_per_object(const GroundTruth& truth) {
  std::vector<int> count(truth.objects.size(), 0);
  for (const Vec3& p : truth.seen_surface_xyz) {
    std::size_t best = 0;
    double best_m = 1e9;
    for (std::size_t i = 0; i < truth.objects.size(); ++i) {
      const double d = distance_to_surface_xyz(truth.objects[i], p);
      if (d < best_m) best_m = d, best = i;
    }
    EXPECT_LT(best_m, 1e-9);
    ++count[best];
  }
  return count;
}

TEST(DroneDemo, LoadsAndFliesThreePassesAtThreeHeights) {
  const AppConfig config = load_config(source_path("config/demo_drone.yaml"), {});
  EXPECT_EQ(config.geometry.mode, GeometryMode::Ring3d);
  EXPECT_EQ(config.source_uri, "sim:" + source_path("config/scenes/drone_poles.yaml"));
  EXPECT_LT(config.map.slice_z_min_m, 0.8);
  EXPECT_GT(config.map.slice_z_max_m, 2.0);
  const std::unique_ptr<SimSource> sim = open_sim(config);
  ASSERT_TRUE(sim);
  ASSERT_EQ(sim->sensor_count(), 1);
  std::map<long, std::set<long>> headings_deg_by_height_cm;  // level straight flight only
  int frames = 0;
  while (std::optional<Frame> f = sim->next()) {
    ++frames;
    EXPECT_EQ(f->sensor_index, 0);
    const Twist2 v = sim->trajectory().velocity_at(f->stamp_s);
    if (v.vz_mps != 0.0 || v.yaw_rate_rps != 0.0) continue;
    const Iso3& T = f->T_world_base;
    const double yaw_deg = std::atan2(T.linear()(1, 0), T.linear()(0, 0)) / kDeg;
    headings_deg_by_height_cm[std::lround(T.translation().z() * 100)].insert(std::lround(yaw_deg));
  }
  EXPECT_EQ(frames, sim->sweep_count());
  const std::map<long, std::set<long>> expected{{80, {0}}, {140, {120}}, {200, {-120}}};
  EXPECT_EQ(headings_deg_by_height_cm, expected);
  const GroundTruth& truth = *sim->truth();
  const std::vector<int> seen = seen_per_object(truth);
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_GE(seen[i], 10) << truth.objects[i].name;
  }
  // A tall pole is seen from the radar's heights: the lowest and highest pass (0.75, 1.95 m).
  double lo = 9, hi = -9;
  for (const Vec3& p : truth.seen_surface_xyz) {
    if (distance_to_surface_xyz(truth.objects[0], p) < 1e-9) {
      lo = std::min(lo, p.z());
      hi = std::max(hi, p.z());
    }
  }
  EXPECT_NEAR(lo, 0.75, 1e-9);
  EXPECT_NEAR(hi, 1.95, 1e-9);
}

TEST(DroneDemo, ReceiverOptionLoads) {
  const std::string file = source_path("config/demo_drone.yaml");
  EXPECT_EQ(load_config(file, {"sim.receivers=3"}).sim.receivers, 3);
  EXPECT_THROW(load_config(file, {"sim.receivers=4"}), ConfigError);
  EXPECT_THROW(load_config(file, {"sim.receivers=2.5"}), ConfigError);
}

TEST(TwoSensorDemo, LoadsWithBothMountsAndBothRadarsSeeTheReflectors) {
  const std::string file = source_path("config/demo_two_sensor.yaml");
  const AppConfig config = load_config(file, {});
  EXPECT_EQ(config.geometry.mode, GeometryMode::TwoSensor3d);
  const std::vector<RadarMount> belief = configured_mounts(config);
  ASSERT_EQ(belief.size(), 2u);
  EXPECT_DOUBLE_EQ(belief[0].z, 0.25);
  EXPECT_DOUBLE_EQ(belief[1].z, -0.25);
  EXPECT_DOUBLE_EQ(belief[1].pitch_deg, -8.0);
  const std::unique_ptr<SimSource> sim = open_sim(config);
  ASSERT_TRUE(sim);
  ASSERT_EQ(sim->sensor_count(), 2);
  for (int s = 0; s < 2; ++s) {  // the scene's true mounts agree with the configured belief
    EXPECT_TRUE(sim->true_mount(s).T_base_radar().isApprox(belief[static_cast<std::size_t>(s)].T_base_radar()));
  }
  std::map<int, int> per_sensor;
  while (std::optional<Frame> f = sim->next()) ++per_sensor[f->sensor_index];
  EXPECT_LE(std::abs(per_sensor[0] - per_sensor[1]), 1);
  EXPECT_GT(per_sensor[1], 4000);
  const GroundTruth& truth = *sim->truth();
  ASSERT_EQ(truth.radar_paths.size(), 2u);
  const std::vector<int> seen = seen_per_object(truth);
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_GE(seen[i], 1) << truth.objects[i].name;
  // Every reflector is seen clearly (20 dB over the noise) by BOTH radars within one sweep period,
  // at many moments along the run: the two-sensor intersection has common targets.
  const double duration_s = sim->trajectory().duration_s();
  const std::vector<SceneObject> scene_objects = load_scene(source_path("config/scenes/drone_two_sensor.yaml")).objects;
  for (std::size_t i = 0; i < truth.objects.size(); ++i) {
    if (truth.objects[i].kind != ObjectKind::Point) continue;
    int both = 0;
    for (double t = 0.0; t <= duration_s; t += 0.1) {
      bool all = true;
      for (int s = 0; s < 2; ++s) {
        const std::vector<Echo> echoes = scene_echoes(scene_objects, sim->true_T_world_radar(t, s),
                                                      sim->true_v_world_radar_mps(t, s), config.radar, config.sim);
        bool seen_here = false;
        for (const Echo& e : echoes) {
          seen_here = seen_here || (e.object_index == static_cast<int>(i) && e.amplitude_v > 10 * config.sim.noise_v);
        }
        all = all && seen_here;
      }
      both += all ? 1 : 0;
    }
    std::cout << truth.objects[i].name << ": both radars see it clearly for " << 0.1 * both << " s\n";
    EXPECT_GE(both, 50) << truth.objects[i].name;  // 5 s of common view or more
  }
}

TEST(TwoSensorDemo, ASingleSensorGeometryCannotRunTheTwoRadarScene) {
  const AppConfig config = load_config(source_path("config/demo_two_sensor.yaml"), {"geometry.mode=ring3d"});
  try {
    open_source(config.source_uri, config);
    FAIL() << "no error";
  } catch (const SourceError& e) {
    EXPECT_NE(std::string(e.what()).find("radar_mounts: lists 2 radars but the configuration describes 1"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace omni
