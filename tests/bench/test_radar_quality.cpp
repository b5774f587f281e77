// The random-scene quality benchmark (bench/quality/layout_score.hpp) on a small fixed set of
// seeds: the layouts are deterministic and valid, and the method keeps its floors on them. The
// floors sit a little below what the method achieves on these seeds (docs/quality.md has the
// tables over 20 layouts), so a regression fails here; radar_quality prints the figures over more.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <ostream>
#include <set>
#include <string>

#include "quality/layout_score.hpp"

namespace omni {
namespace {

using quality::LayoutScore;
using quality::Summary;

constexpr LayoutGeometry kAll[] = {LayoutGeometry::Side, LayoutGeometry::Forward, LayoutGeometry::Ring,
                                   LayoutGeometry::TwoSensor};

TEST(RandomLayout, SameSeedSameSceneAndSeedsDiffer) {
  for (LayoutGeometry g : kAll) {
    std::set<std::string> texts;
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
      const RandomLayout a = random_layout(g, seed), b = random_layout(g, seed);
      EXPECT_EQ(a.yaml, b.yaml) << layout_geometry_name(g) << " seed " << seed;
      texts.insert(a.yaml);
      // Valid and populated: parsed by the scene loader, a wall or panel and >= 2 other objects.
      int walls = 0;
      for (const SceneObject& o : a.scene.objects) walls += o.kind == ObjectKind::Wall;
      EXPECT_EQ(walls, 1) << a.yaml;
      EXPECT_GE(a.scene.objects.size(), 3u) << a.yaml;
      EXPECT_TRUE(a.scene.odometry_noise) << a.yaml;
      EXPECT_EQ(a.scene.radar_mounts.size(), g == LayoutGeometry::TwoSensor ? 2u : 1u);
    }
    EXPECT_EQ(texts.size(), 40u) << layout_geometry_name(g);
  }
}

TEST(RandomLayout, ObjectsApartAndOffThePath) {
  for (LayoutGeometry g : kAll) {
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
      const RandomLayout l = random_layout(g, seed);
      for (std::size_t i = 0; i < l.scene.objects.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j) {
          const SceneObject &a = l.scene.objects[i], &b = l.scene.objects[j];
          if (a.kind == ObjectKind::Wall || b.kind == ObjectKind::Wall) continue;
          EXPECT_GE((a.center_xy - b.center_xy).norm(), 0.35 - 1e-9) << l.yaml;
        }
      }
      // The robot never drives through an object: its path keeps 0.25 m (ground) to every one.
      const Trajectory path(l.scene.trajectory);
      for (double t = 0.0; t <= path.duration_s(); t += 0.5) {
        const Vec2 p(path.at(t).x_m, path.at(t).y_m);
        for (const SceneObject& o : l.scene.objects)
          EXPECT_GE(distance_to_surface_xy(o, p), 0.2) << l.scene.name << " " << o.name << " t " << t;
      }
    }
  }
}

// Floors per geometry over the fixed seeds: mean F1, worst F1, mean object recall, mean
// precision, mean side accuracy (planar only), median position error (m).
struct Floors {
  LayoutGeometry geometry;
  double f1_mean, f1_worst, object_recall_mean, precision_mean, side_mean, position_error_max_m;
  std::vector<std::string> overrides;  // two_sensor3d: free space off, 30x cheaper (F1 within 0.03)
};

// Names the case in test listings (instead of the struct's bytes).
void PrintTo(const Floors& f, std::ostream* os) {
  *os << layout_geometry_name(f.geometry);
}

class QualityFloors : public ::testing::TestWithParam<Floors> {};

constexpr std::uint64_t kSeeds[] = {1, 2, 3};

TEST_P(QualityFloors, HoldOnFixedSeeds) {
  const Floors f = GetParam();
  std::vector<LayoutScore> scores;
  for (std::uint64_t seed : kSeeds)
    scores.push_back(quality::score_layout(f.geometry, seed, std::string(OMNI_SOURCE_DIR) + "/config", f.overrides));
  const Summary s = quality::summarize(scores);
  std::string detail;
  for (const LayoutScore& x : scores) {
    detail += "\n  seed " + std::to_string(x.seed) + ": F1 " + std::to_string(x.f1) + " P " +
              std::to_string(x.precision) + " objects " + std::to_string(x.objects_found) + "/" +
              std::to_string(x.objects_seen) + " side " + std::to_string(x.side_accuracy());
  }
  SCOPED_TRACE(std::string(layout_geometry_name(f.geometry)) + detail);
  std::printf("%s\n", quality::table_row(f.geometry, s).c_str());
  EXPECT_GE(s.f1_mean, f.f1_mean);
  EXPECT_GE(s.f1_worst, f.f1_worst);
  EXPECT_GE(s.object_recall_mean, f.object_recall_mean);
  EXPECT_GE(s.precision_mean, f.precision_mean);
  if (f.side_mean > 0.0) {
    EXPECT_GE(s.side_mean, f.side_mean);
  }
  EXPECT_GE(s.position_error_median_m, 0.0);
  EXPECT_LE(s.position_error_median_m, f.position_error_max_m);
}

// Set a little below the figures of the current method on kSeeds (docs/quality.md).
INSTANTIATE_TEST_SUITE_P(
    Geometries, QualityFloors,
    // measured on kSeeds: side2d 0.861 [0.776] P 0.887; forward2d 0.925 [0.841] P 0.921 objects
    // 0.907 side 1.000; ring3d 0.629 [0.374] P 0.613; two_sensor3d 0.720 [0.555] P 0.621 (session
    // 12: the fits weigh their ranges by the odometry's walk, the ratios in the track splits and
    // model checks; before: side2d 0.857 [0.772] P 0.876; forward2d 0.882 [0.748] P 0.833 objects
    // 0.926; ring3d 0.615 [0.351] P 0.594; two_sensor3d 0.720 [0.551] P 0.621) (session
    // 11: the odometry's walk in the fits' and own angles' errors, fit spreads, DOA bearings in the
    // planar fits; before: side2d 0.843 [0.773] P 0.845 objects 1.000 side 1.000 pos 0.006;
    // forward2d 0.873 [0.742] P 0.855 objects 0.852 side 0.998 pos 0.006 (before the mileage over
    // chords and the odometry's walk in the dynamic test: side2d 0.849 [0.778] P 0.837, forward2d
    // 0.885 [0.827] P 0.899; seed 3's pole dead ahead was called moving, now it is mapped 7-9 cm
    // off its place by the odometry's drift); ring3d 0.615 [0.351] P 0.594 objects 0.833 (0.632
    // [0.364] before); two_sensor3d 0.710 [0.557] P 0.599 pos 0.021 (without the pass alignment
    // 0.655 [0.576] P 0.534; 0.645 before the chords) (before walls and
    // near-axis points in track fusion: side2d 0.824 [0.755] P 0.811; forward2d 0.888 [0.826]
    // P 0.934 objects 0.785); ring3d 0.632 [0.364] P 0.599 objects 0.833 pos 0.009 (0.618 P
    // 0.579 before tracks were split where they change reflector; before its track fusion: 0.542 [0.356] P 0.439
    // objects 0.917); two_sensor3d 0.645 [0.541] P 0.525 objects 1.000 pos 0.016 (before the pair fits stopped needing
    // their own intersections' agreement: 0.522 [0.455] P 0.379) (before geometry.track_fusion: side2d 0.789 P 0.747,
    // forward2d 0.777 P 0.733, two_sensor3d 0.477 P 0.334)
    ::testing::Values(
        Floors{LayoutGeometry::Side, 0.84, 0.75, 0.99, 0.87, 0.99, 0.025},
        Floors{LayoutGeometry::Forward, 0.90, 0.82, 0.90, 0.90, 0.98, 0.015},
        Floors{LayoutGeometry::Ring, 0.61, 0.36, 0.8, 0.59, 0.0, 0.015},
        Floors{LayoutGeometry::TwoSensor, 0.70, 0.53, 0.99, 0.60, 0.0, 0.025, {"geometry.free_space=false"}}),
    [](const auto& info) { return std::string(layout_geometry_name(info.param.geometry)); });

// Track fusion (geometry.track_fusion) against the detections' own angles, same seeds: the
// precision it gains per geometry (measured: side2d +0.065, forward2d +0.084, ring3d +0.162,
// two_sensor3d +0.200; forward2d gained +0.203 while the dynamic test, blind to the odometry's
// walk, kept the reflectors ahead out of both runs).
TEST(QualityScore, TrackFusionRaisesPrecision) {
  struct Case {
    LayoutGeometry geometry;
    double gain;
    std::vector<std::string> overrides;
  };
  for (const Case& c :
       {Case{LayoutGeometry::Side, 0.04, {}}, Case{LayoutGeometry::Forward, 0.06, {}},
        Case{LayoutGeometry::Ring, 0.10, {}}, Case{LayoutGeometry::TwoSensor, 0.03, {"geometry.free_space=false"}}}) {
    std::vector<LayoutScore> on, off;
    std::vector<std::string> without = c.overrides;
    without.push_back("geometry.track_fusion=false");
    for (std::uint64_t seed : kSeeds) {
      on.push_back(quality::score_layout(c.geometry, seed, std::string(OMNI_SOURCE_DIR) + "/config", c.overrides));
      off.push_back(quality::score_layout(c.geometry, seed, std::string(OMNI_SOURCE_DIR) + "/config", without));
      EXPECT_GT(on.back().report["counts"]["track_fused"].get<long>(), 0) << layout_geometry_name(c.geometry);
      EXPECT_EQ(off.back().report["counts"]["track_fused"].get<long>(), 0);
    }
    const Summary a = quality::summarize(on), b = quality::summarize(off);
    EXPECT_GE(a.precision_mean, b.precision_mean + c.gain) << layout_geometry_name(c.geometry);
    EXPECT_GE(a.f1_mean, b.f1_mean) << layout_geometry_name(c.geometry);
  }
}

TEST(QualityScore, SameSeedSameNumbers) {
  const LayoutScore a = quality::score_layout(LayoutGeometry::Side, 7, std::string(OMNI_SOURCE_DIR) + "/config");
  const LayoutScore b = quality::score_layout(LayoutGeometry::Side, 7, std::string(OMNI_SOURCE_DIR) + "/config");
  EXPECT_EQ(a.f1, b.f1);
  EXPECT_EQ(a.precision, b.precision);
  EXPECT_EQ(a.mapped, b.mapped);
  EXPECT_EQ(a.objects_found, b.objects_found);
  EXPECT_EQ(a.side_right, b.side_right);
  EXPECT_GT(a.mapped, 0);
}

// two_sensor3d's passes aligned on the reflectors they share (geometry.pass_alignment) against
// the odometry's frame as it drifted, same seeds: every layout matches landmarks, and F1 and
// precision rise (measured: F1 0.655 -> 0.710, precision 0.534 -> 0.599).
TEST(QualityScore, PassAlignmentRaisesTwoSensorF1) {
  std::vector<LayoutScore> on, off;
  for (std::uint64_t seed : kSeeds) {
    on.push_back(quality::score_layout(LayoutGeometry::TwoSensor, seed, std::string(OMNI_SOURCE_DIR) + "/config",
                                       {"geometry.free_space=false"}));
    off.push_back(quality::score_layout(LayoutGeometry::TwoSensor, seed, std::string(OMNI_SOURCE_DIR) + "/config",
                                        {"geometry.free_space=false", "geometry.pass_alignment=false"}));
    EXPECT_GE(on.back().report["counts"]["pass_alignment_matches"].get<long>(), 3) << seed;
    EXPECT_GT(on.back().report["counts"]["pass_alignment_landmarks"].get<long>(), 2) << seed;
    EXPECT_EQ(off.back().report["counts"]["pass_alignment_matches"].get<long>(), 0) << seed;
  }
  const Summary a = quality::summarize(on), b = quality::summarize(off);
  EXPECT_GE(a.f1_mean, b.f1_mean + 0.04);
  EXPECT_GE(a.precision_mean, b.precision_mean + 0.04);
}

// The odometry's walk in the planar placements' errors (the track fits' covariances and the own
// angles' cross-range errors): told the odometry's noise, side2d and forward2d map fewer cells off
// the surfaces than when told it is exact (measured on kSeeds: side2d precision 0.840 -> 0.876,
// forward2d F1 0.823 -> 0.882, precision 0.791 -> 0.833). The exact-odometry setting also drops
// the walk from the dynamic test.
TEST(QualityScore, TheOdometrysWalkInThePlanarErrorsRaisesPrecision) {
  for (const LayoutGeometry g : {LayoutGeometry::Side, LayoutGeometry::Forward}) {
    std::vector<LayoutScore> told, untold;
    for (std::uint64_t seed : kSeeds) {
      told.push_back(quality::score_layout(g, seed, std::string(OMNI_SOURCE_DIR) + "/config"));
      untold.push_back(quality::score_layout(g, seed, std::string(OMNI_SOURCE_DIR) + "/config",
                                             {"doppler.odometry_noise_per_sqrt_m=0"}));
    }
    const Summary a = quality::summarize(told), b = quality::summarize(untold);
    EXPECT_GE(a.precision_mean, b.precision_mean + 0.02) << layout_geometry_name(g);
    EXPECT_GE(a.f1_mean, b.f1_mean + 0.01) << layout_geometry_name(g);
  }
}

// forward2d: a detection whose place its track's fit knows only beyond the cross-range gate is
// spread about the fit's bearing (config/forward.yaml, geometry.spread_max_arc_m) instead of
// dropped. Since the track fits weigh the ranges by the odometry's walk (whiten_walk), few are
// left that uncertain; on layouts 1-6 the spreads still find one reflector more (measured: object
// recall 0.854 -> 0.878, precision 0.914 -> 0.898).
TEST(QualityScore, SpreadingFindsTheReflectorsNearTheLineOfTravel) {
  std::vector<LayoutScore> spread, dropped;
  long spread_count = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    spread.push_back(quality::score_layout(LayoutGeometry::Forward, seed, std::string(OMNI_SOURCE_DIR) + "/config"));
    dropped.push_back(quality::score_layout(LayoutGeometry::Forward, seed, std::string(OMNI_SOURCE_DIR) + "/config",
                                            {"geometry.spread_max_arc_m=0"}));
    spread_count += spread.back().report["counts"]["spread_uncertain"].get<long>();
    EXPECT_EQ(dropped.back().report["counts"]["spread_uncertain"].get<long>(), 0) << seed;
  }
  const Summary a = quality::summarize(spread), b = quality::summarize(dropped);
  std::printf("spread %ld detections: object recall %.3f -> %.3f, precision %.3f -> %.3f\n", spread_count,
              b.object_recall_mean, a.object_recall_mean, b.precision_mean, a.precision_mean);
  EXPECT_GT(spread_count, 10);
  EXPECT_GE(a.object_recall_mean, b.object_recall_mean + 0.02);
  EXPECT_GE(a.precision_mean, 0.85);
}

// side2d layout 29: a glass panel 28 deg off the path is seen face-on (its echo at the foot of
// the perpendicular) over the first 0.8 m only. The rest of the pass looks at it obliquely and
// gets no echo; with a 60 deg miss view cone those misses cleared it (F1 0.198, panel missed),
// within the default cone, a flat patch's backscatter lobe, it stays (F1 0.904).
TEST(QualityScore, AGlassPanelSeenFaceOnBrieflySurvivesTheObliqueMisses) {
  const std::string config = std::string(OMNI_SOURCE_DIR) + "/config";
  const auto panel_found = [](const LayoutScore& s) {
    return std::find(s.missed.begin(), s.missed.end(), "panel") == s.missed.end();
  };
  const LayoutScore narrow = quality::score_layout(LayoutGeometry::Side, 29, config);
  const LayoutScore wide = quality::score_layout(LayoutGeometry::Side, 29, config, {"map.miss_view_cone_deg=60"});
  std::printf("side2d layout 29: F1 %.3f within the default cone, %.3f within 60 deg\n", narrow.f1, wide.f1);
  EXPECT_TRUE(panel_found(narrow));
  EXPECT_FALSE(panel_found(wide));
  EXPECT_GE(narrow.f1, 0.85);
  EXPECT_GT(narrow.report["counts"]["free_space_out_of_view"].get<long>(), 0);
}

}  // namespace
}  // namespace omni
