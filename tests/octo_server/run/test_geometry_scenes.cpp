// Every reprojection geometry end to end on its shipped, seeded simulated scene, with the floors
// of the forward-looking (DOA side), ring3d, two-sensor and free-space requirements.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "cone_projection/side_choice.hpp"
#include "octo_server/config/loader.hpp"
#include "octo_server/run/offline_run.hpp"
#include "octo_server/run/source_factory.hpp"
#include "sim/scene.hpp"
#include "support/scene_run.hpp"

namespace omni {
namespace {

const std::string kRoot = OMNI_SOURCE_DIR;

using test::map_config;

int found_objects(const Quality& q) {
  int n = 0;
  for (const ObjectQuality& o : q.objects) n += o.found ? 1 : 0;
  return n;
}

// Sign of the side of the horizontal line through p along v on which x lies (+1 left).
int side_of(const Vec3& p, const Vec3& v, const Vec3& x) {
  const double c = v.x() * (x.y() - p.y()) - v.y() * (x.x() - p.x());
  return c > 0.0 ? 1 : -1;
}

// Attributes every mapped detection to the compact object whose near surface lies at its range
// (the truth, independent of the mapping) and compares the sides of the path.
class SideAudit : public PipelineObserver {
 public:
  explicit SideAudit(std::vector<SceneObject> objects) : objects_(std::move(objects)) {}
  void on_line(const RangeLine&) override {}
  void on_detection(const Detection& d, const std::optional<Vec3>& p_world) override {
    if (!d.doa_theta_rad) return;  // only detections with a DOA estimate
    const SceneObject* best = nullptr;
    double best_miss = 0.03;  // attributed only when one object's range matches to 3 cm
    for (const SceneObject& o : objects_) {
      if (o.kind == ObjectKind::Wall) continue;
      const Vec2 rel = o.center_xy - d.p_world_radar.head<2>();
      const double miss = std::abs(rel.norm() - o.radius_m - d.range_m);
      if (miss < best_miss) best_miss = miss, best = &o;
    }
    if (!best) return;
    const Vec3 centre(best->center_xy.x(), best->center_xy.y(), 0.0);
    const int truth = side_of(d.p_world_radar, d.v_dir_world, centre);
    // The DOA's own verdict on every detection clear of the path and strong enough.
    if (std::abs(*d.doa_theta_rad) > 10.0 * M_PI / 180.0 && d.snr_db > 15.0) {
      ++doa_clear;
      if (static_cast<int>(choose_side(d, 5.0)) == truth) ++doa_clear_correct;
    }
    if (!p_world) return;  // the rest counts mapped detections only
    ++attributed;
    if (truth == side_of(d.p_world_radar, d.v_dir_world, *p_world)) ++true_side;
  }
  long attributed = 0, true_side = 0;
  long doa_clear = 0, doa_clear_correct = 0;

 private:
  std::vector<SceneObject> objects_;
};

TEST(GeometryScenes, ForwardLookingPutsDetectionsOnTheTrueSide) {
  SideAudit audit(load_scene(kRoot + "/config/scenes/forward_obstacles.yaml").objects);
  const RunResult r = map_config(kRoot + "/config/forward.yaml", {}, &audit);
  ASSERT_TRUE(r.quality);
  ASSERT_GT(audit.attributed, 200);
  const double side_accuracy = static_cast<double>(audit.true_side) / static_cast<double>(audit.attributed);
  std::printf("forward2d side accuracy: %ld of %ld attributed detections (%.3f)\n", audit.true_side, audit.attributed,
              side_accuracy);
  EXPECT_GE(side_accuracy, 0.90) << audit.true_side << " of " << audit.attributed;
  ASSERT_GT(audit.doa_clear, 200);
  const double doa_accuracy = static_cast<double>(audit.doa_clear_correct) / static_cast<double>(audit.doa_clear);
  std::printf("DOA side (|theta| > 10 deg, SNR > 15 dB): %ld of %ld (%.3f)\n", audit.doa_clear_correct, audit.doa_clear,
              doa_accuracy);
  EXPECT_GE(doa_accuracy, 0.95);
  EXPECT_GE(r.quality->precision, 0.7);
  // Every obstacle on either side is found (the glass wall parallel to the path is never
  // illuminated at normal incidence by a forward-looking radar).
  for (const ObjectQuality& o : r.quality->objects)
    if (o.kind != ObjectKind::Wall) {
      EXPECT_TRUE(o.found) << o.name;
    }
  EXPECT_GT(r.report["counts"]["side_left"].get<long>(), 100);
  EXPECT_GT(r.report["counts"]["side_right"].get<long>(), 100);
}

TEST(GeometryScenes, Ring3dDroneFindsThePolesAfterThreePasses) {
  const RunResult r = map_config(kRoot + "/config/demo_drone.yaml");
  ASSERT_TRUE(r.quality);
  const Quality& q = *r.quality;
  const double object_recall = static_cast<double>(found_objects(q)) / static_cast<double>(q.objects.size());
  EXPECT_GE(object_recall, 0.8);
  EXPECT_GE(q.precision, 0.5);
  EXPECT_EQ(r.report["geometry_mode"], "ring3d");
  EXPECT_GE(r.report["quality"]["position_error_median_m"].get<double>(), 0.0);
}

TEST(GeometryScenes, Ring3dElevationWeightFindsThePanelSeenByOnePass) {
  // The drywall panel faces one pass only; with the rim's evidence spread by arc length alone it
  // never reaches the occupancy threshold; weighted towards the beam plane it is mapped.
  const RunResult off = map_config(kRoot + "/config/demo_drone.yaml", {"geometry.ring_elevation_sigma_deg=0"});
  const RunResult on = map_config(kRoot + "/config/demo_drone.yaml");
  ASSERT_TRUE(off.quality && on.quality);
  EXPECT_EQ(found_objects(*on.quality), static_cast<int>(on.quality->objects.size()));
  EXPECT_GT(found_objects(*on.quality), found_objects(*off.quality));
  EXPECT_GE(on.quality->precision, 0.9);
  EXPECT_GE(on.quality->f1, off.quality->f1 + 0.2);
}

TEST(GeometryScenes, Ring3dElevationDoaFromAThirdReceiverNarrowsTheArcs) {
  // Rims spread by arc length alone, so that the elevation DOA is what narrows them.
  const RunResult two = map_config(kRoot + "/config/demo_drone.yaml", {"geometry.ring_elevation_sigma_deg=0"});
  const RunResult three =
      map_config(kRoot + "/config/demo_drone.yaml", {"sim.receivers=3", "geometry.ring_elevation_sigma_deg=0"});
  ASSERT_TRUE(two.quality && three.quality);
  std::printf("ring3d precision: 2 receivers %.3f, 3 receivers %.3f\n", two.quality->precision,
              three.quality->precision);
  EXPECT_GE(three.quality->precision, two.quality->precision + 0.2);
  EXPECT_GE(found_objects(*three.quality), found_objects(*two.quality));
}

TEST(GeometryScenes, TwoSensorIntersectionsLandWithinTwoVoxels) {
  const RunResult r = map_config(kRoot + "/config/demo_two_sensor.yaml");
  ASSERT_TRUE(r.quality);
  const Quality& q = *r.quality;
  EXPECT_EQ(found_objects(q), static_cast<int>(q.objects.size()));
  EXPECT_GE(q.position_error_median_m, 0.0);
  EXPECT_LE(q.position_error_median_m, 2 * 0.025);
  EXPECT_GT(r.report["counts"]["two_sensor_pairs"].get<long>(), 1000);
}

struct FreeSpaceCase {
  const char* config;
  const char* scene;  // "" keeps the config's own scene
};

class FreeSpaceScenes : public ::testing::TestWithParam<FreeSpaceCase> {};

TEST_P(FreeSpaceScenes, FreeSpaceDoesNotLowerF1) {
  const FreeSpaceCase c = GetParam();
  std::vector<std::string> base;
  if (*c.scene) base.push_back(std::string("source.uri=sim:") + kRoot + "/config/scenes/" + c.scene);
  auto with = [&](bool on) {
    std::vector<std::string> o = base;
    o.push_back(on ? "geometry.free_space=true" : "geometry.free_space=false");
    const RunResult r = map_config(kRoot + "/config/" + c.config, o);
    EXPECT_TRUE(r.quality);
    if (on) {
      EXPECT_GT(r.report["counts"]["free_space_updates"].get<long>(), 0);
    }
    return r.quality ? r.quality->f1 : 0.0;
  };
  // Free space may move a cell at an object's edge (a miss before its first hit): at most
  // 0.002 of F1, about one cell of the few hundred these scenes map.
  const double off = with(false), on = with(true);
  EXPECT_GE(on, off - 0.002) << "free space off " << off << ", on " << on;
}

INSTANTIATE_TEST_SUITE_P(Shipped, FreeSpaceScenes,
                         ::testing::Values(FreeSpaceCase{"default.yaml", ""},
                                           FreeSpaceCase{"default.yaml", "corridor_glass.yaml"},
                                           FreeSpaceCase{"default.yaml", "office_chair.yaml"},
                                           FreeSpaceCase{"forward.yaml", ""}, FreeSpaceCase{"demo_drone.yaml", ""},
                                           FreeSpaceCase{"demo_two_sensor.yaml", ""}));

// geometry.free_space_every_lines: every n-th line's misses with n lines' weight. On the 2D
// scenes, n = 4 against n = 1: about a quarter of the miss updates, the same F1, and most of the
// same voxels free (FreeSpaceScenes covers the 3D configs, which ship n = 4).
TEST(GeometryScenes, FreeSpaceEveryNthLineStandsForTheLinesBetween) {
  for (const char* config : {"default.yaml", "forward.yaml"}) {
    struct Mapped {
      long updates = 0;
      double f1 = 0.0;
      std::set<std::array<std::uint16_t, 3>> free;
    };
    const auto run = [&](int every) {
      const std::string file = kRoot + "/config/" + config;
      const AppConfig app =
          load_config(file, {"geometry.free_space=true", "geometry.free_space_every_lines=" + std::to_string(every)});
      auto source = open_source(app.source_uri, app);
      RadarMap map(app.map);
      RunControls controls;
      controls.config_file = file;
      const RunResult r = run_offline(app, *source, map, controls);
      Mapped m;
      m.updates = r.report["counts"]["free_space_updates"].get<long>();
      m.f1 = r.quality ? r.quality->f1 : 0.0;
      for (auto it = map.tree().begin_leafs(); it != map.tree().end_leafs(); ++it) {
        if (it->getLogOdds() >= 0.0f) continue;
        for_each_finest_key(map.tree(), it, [&](const octomap::OcTreeKey& k) { m.free.insert({k[0], k[1], k[2]}); });
      }
      return m;
    };
    const Mapped one = run(1), four = run(4);
    std::size_t both = 0;
    for (const auto& k : four.free) both += one.free.count(k);
    const double jaccard = static_cast<double>(both) / static_cast<double>(one.free.size() + four.free.size() - both);
    std::printf("%s: free-space updates %ld -> %ld, F1 %.4f -> %.4f, free voxels %zu -> %zu, Jaccard %.3f\n", config,
                one.updates, four.updates, one.f1, four.f1, one.free.size(), four.free.size(), jaccard);
    EXPECT_GT(four.updates, 0) << config;
    EXPECT_LT(four.updates, one.updates * 0.3) << config;
    EXPECT_GE(four.f1, one.f1 - 0.005) << config;
    EXPECT_GT(jaccard, 0.5) << config;
  }
}

// The two-sensor drone flies past the drywall panel at three headings: passes that see it
// edge-on get no echo from it and, judging every miss, would clear what the face-on pass mapped
// (F1 0.778 against 0.844 without free space). Judging misses only within
// map.miss_view_cone_deg of a hit direction keeps it (0.848).
TEST(GeometryScenes, MissViewConeKeepsSurfacesSeenFromOneSide) {
  const auto f1 = [&](const char* cone) {
    // The shell samples at their weight (0.2): the shipped solid free space at its weight 0.005
    // lowers this scene's F1 less without the cones (0.955 -> 0.947).
    const RunResult r = map_config(kRoot + "/config/demo_two_sensor.yaml",
                                   {"geometry.free_space=true", "geometry.free_space_solid=false",
                                    "geometry.free_space_weight=0.2", std::string("map.miss_view_cone_deg=") + cone});
    EXPECT_TRUE(r.quality);
    if (std::string(cone) != "180") {
      EXPECT_GT(r.report["counts"]["free_space_out_of_view"].get<long>(), 0);
    }
    return r.quality ? r.quality->f1 : 0.0;
  };
  const double every_miss = f1("180"), within_cone = f1("60");
  std::printf("two-sensor F1 with free space: every miss %.3f, misses within 60 deg %.3f\n", every_miss, within_cone);
  // Measured with track fusion: 0.853 -> 0.902 (the fused hits are tighter, so every-miss
  // free space costs less than it did, 0.05 and more, without fusion); with the mileage over
  // chords 0.915 -> 0.947 (summed steps: 0.881 -> 0.954; chords of 1-5 cm give 0.944-0.957 with
  // the cones, the lines falling elsewhere on the turns); with the pass alignment 0.916 -> 0.947.
  EXPECT_GE(within_cone, every_miss + 0.02);
}

TEST(GeometryScenes, FrameOfAnUnconfiguredRadarIsRejected) {
  const AppConfig config = load_config(kRoot + "/config/default.yaml", {});
  RadarMap map(config.map);
  MappingPipeline pipeline(pipeline_options(config), map);
  Frame frame;
  frame.sensor_index = 1;  // side2d configures one radar
  EXPECT_THROW(pipeline.process(frame), std::invalid_argument);
  EXPECT_EQ(map.n_updates(), 0u);
}

}  // namespace
}  // namespace omni
