// Forward-looking radar (forward2d) on scenes made for these tests (tests/data/scenes): a static
// can nearly straight ahead is mapped, not taken for a moving target; a target that really
// moves is still suppressed; per-track side decisions leave no mirror ghosts, on fixed and on
// seeded random two-sided layouts, also with the radar mounted off the centre line and squinted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "octo_server/config/loader.hpp"
#include "octo_server/pipeline/pipeline.hpp"
#include "octo_server/run/source_factory.hpp"
#include "sim/profile_render.hpp"
#include "sim/scene.hpp"
#include "support/scene_run.hpp"

namespace omni {
namespace {

const std::string kRoot = OMNI_SOURCE_DIR;
const std::string kForward = kRoot + "/config/forward.yaml";
const std::string kScenes = kRoot + "/tests/data/scenes/";

RunResult map_forward(const std::string& scene_path, std::vector<std::string> overrides = {}) {
  overrides.push_back("source.uri=sim:" + scene_path);
  return test::map_config(kForward, overrides);
}

long count(const RunResult& r, const char* key) {
  return r.report["counts"][key].get<long>();
}

const ObjectQuality* object(const Quality& q, const std::string& name) {
  for (const ObjectQuality& o : q.objects)
    if (o.name == name) return &o;
  return nullptr;
}

// Occupied slice cells near the mirror image (across the radar's straight path y = path_y) of a
// can that are not near any real object: ghosts of the side ambiguity.
int mirror_ghost_cells(const SliceGrid& g, const std::vector<SceneObject>& objects, double path_y) {
  int ghosts = 0;
  for (int iy = 0; iy < g.height; ++iy)
    for (int ix = 0; ix < g.width; ++ix) {
      if (g.at(ix, iy) != SliceGrid::kOccupied) continue;
      const Vec2 c = g.center(ix, iy);
      bool near_real = false, near_mirror = false;
      for (const SceneObject& o : objects) {
        if (o.kind == ObjectKind::Wall) continue;
        const Vec2 mirror(o.center_xy.x(), 2.0 * path_y - o.center_xy.y());
        if ((c - o.center_xy).norm() < o.radius_m + 0.1) near_real = true;
        if ((c - mirror).norm() < o.radius_m + 0.1) near_mirror = true;
      }
      if (near_mirror && !near_real) ++ghosts;
    }
  return ghosts;
}

TEST(ForwardTracks, CanNearlyStraightAheadIsMappedNotTakenForMoving) {
  // The physics: 0.3 m off the path, 3.2 m ahead: v_D / v_R = cos(alpha) = 0.996.
  EXPECT_NEAR(3.2 / std::hypot(3.2, 0.3), 0.9956, 1e-4);
  for (const char* seed : {"1", "2", "3"}) {
    const RunResult r = map_forward(kScenes + "forward_straight_ahead.yaml", {std::string("sim.seed=") + seed});
    ASSERT_TRUE(r.quality);
    std::printf("seed %s: edge fits %ld, dynamic tracks %ld, suppressed %ld, mapped %ld, precision %.3f\n", seed,
                count(r, "edge_ratio_clamped"), count(r, "dynamic_tracks"), count(r, "suppressed_dynamic"),
                count(r, "mapped"), r.quality->precision);
    EXPECT_EQ(count(r, "dynamic_tracks"), 0) << "seed " << seed;
    EXPECT_EQ(count(r, "suppressed_dynamic"), 0) << "seed " << seed;
    const ObjectQuality* can = object(*r.quality, "can_ahead");
    ASSERT_NE(can, nullptr);
    EXPECT_TRUE(can->found) << "seed " << seed;
    EXPECT_GE(r.quality->precision, 0.8) << "seed " << seed;
  }
}

TEST(ForwardTracks, CanNearlyStraightAheadIsMappedWithAnOffsetSquintedMount) {
  // The radar 0.08 m left of the centre line, 0.25 m forward, squinted 8 deg to the left.
  const RunResult r = map_forward(kScenes + "forward_straight_ahead.yaml",
                                  {"radar.mount.x=0.25", "radar.mount.y=0.08", "radar.mount.yaw_deg=8"});
  ASSERT_TRUE(r.quality);
  EXPECT_EQ(count(r, "dynamic_tracks"), 0);
  EXPECT_TRUE(object(*r.quality, "can_ahead")->found);
  EXPECT_GE(r.quality->precision, 0.8);
}

// Maps the straight-ahead scene in process; `edit` may change a frame.
template <class Edit>
PipelineStats map_straight_ahead(Edit edit, std::set<std::tuple<int, int, int>>* occupied) {
  const AppConfig config = load_config(kForward, {"source.uri=sim:" + kScenes + "forward_straight_ahead.yaml"});
  auto source = open_source(config.source_uri, config);
  RadarMap map(config.map);
  MappingPipeline pipeline(pipeline_options(config), map);
  while (auto frame = source->next()) {
    edit(*frame);
    pipeline.process(*frame);
  }
  pipeline.finish();
  const auto& tree = map.tree();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it)
    if (tree.isNodeOccupied(*it)) occupied->insert({it.getKey()[0], it.getKey()[1], it.getKey()[2]});
  return pipeline.stats();
}

TEST(ForwardTracks, UncertainSmallAngleDetectionsAreSpreadOrRejectedAndCounted) {
  // Head on, most of the can's detections are too uncertain across the line of sight for the
  // 5 cm gate on their own angles. With spreading on (config/forward.yaml), those with an arc up to
  // 0.6 m are spread instead; the rest stay rejected, and the report counts both (track fusion
  // off: it places these detections itself, see below).
  const std::string scene = kScenes + "forward_straight_ahead.yaml";
  const RunResult gated = map_forward(scene, {"geometry.track_fusion=false", "geometry.spread_max_arc_m=0"});
  const RunResult spread = map_forward(scene, {"geometry.track_fusion=false", "geometry.spread_max_arc_m=0.6"});
  EXPECT_EQ(count(gated, "spread_uncertain"), 0);
  EXPECT_GT(count(gated, "rejected_uncertain"), 30);
  EXPECT_GT(count(spread, "spread_uncertain"), 20);
  EXPECT_EQ(count(spread, "spread_uncertain") + count(spread, "rejected_uncertain"),
            count(gated, "rejected_uncertain"));
  EXPECT_TRUE(object(*spread.quality, "can_ahead")->found);
  EXPECT_EQ(count(spread, "mapped"), count(gated, "mapped") + count(spread, "spread_uncertain"));
}

TEST(ForwardTracks, TrackFusionPlacesTheNearAxisDetectionsOfTheCanAhead) {
  // The same head-on can with track fusion (the default): its track's ranges trilaterate it, so
  // the detections that the gate rejected on their own angles are placed by the fit.
  const std::string scene = kScenes + "forward_straight_ahead.yaml";
  const RunResult gated = map_forward(scene, {"geometry.track_fusion=false"});
  const RunResult fused = map_forward(scene);
  std::printf(
      "fusion off: mapped %ld rejected_uncertain %ld P %.3f R %.3f; on: mapped %ld rejected %ld fused %ld P %.3f R "
      "%.3f\n",
      count(gated, "mapped"), count(gated, "rejected_uncertain"), gated.quality->precision, gated.quality->recall,
      count(fused, "mapped"), count(fused, "rejected_uncertain"), count(fused, "track_fused"), fused.quality->precision,
      fused.quality->recall);
  EXPECT_GT(count(fused, "track_fused"), 30);
  EXPECT_LT(count(fused, "rejected_uncertain"), count(gated, "rejected_uncertain") / 2);
  EXPECT_GT(count(fused, "mapped"), count(gated, "mapped"));
  EXPECT_TRUE(object(*fused.quality, "can_ahead")->found);
}

TEST(ForwardTracks, ACanOnThePathLineIsMappedAsTheObstacleAhead) {
  // Straight ahead, no DOA decides the can's side: its track ends undecided. Its fit (ranges and
  // bearings) places it on the path line; on their own angles (without spreading) its detections
  // are all rejected.
  const std::string scene = kScenes + "forward_on_path.yaml";
  const RunResult own = map_forward(scene, {"geometry.track_fusion=false", "geometry.spread_max_arc_m=0"});
  const RunResult fused = map_forward(scene);
  std::printf("own angles: mapped %ld, undecided tracks %ld; fit: mapped %ld fused %ld P %.3f R %.3f\n",
              count(own, "mapped"), count(own, "side_tracks_undecided"), count(fused, "mapped"),
              count(fused, "track_fused"), fused.quality->precision, fused.quality->recall);
  EXPECT_GE(count(fused, "side_tracks_undecided"), 1);
  EXPECT_FALSE(object(*own.quality, "can_on_path")->found);
  EXPECT_TRUE(object(*fused.quality, "can_on_path")->found);
  EXPECT_GT(count(fused, "track_fused"), 30);
  EXPECT_GE(fused.quality->precision, 0.99);
}

TEST(ForwardTracks, TargetWalkingTowardsTheRadarIsStillSuppressed) {
  // A person straight ahead walks towards the robot (0.2 m/s) at 0.06 m/s for 6 s: v_D / v_R =
  // 1.3, well beyond the fit's noise; then stands (v_D / v_R = 1: still suppressed while
  // tracked). Its echo sits on the boresight (no phase between receivers).
  const AppConfig config = load_config(kForward, {});
  const double lambda = config.radar.wavelength_m();
  auto walker_range = [](double t) { return t < 6.0 ? 3.8 - 0.26 * t : 3.8 - 0.26 * 6.0 - 0.2 * (t - 6.0); };
  std::set<std::tuple<int, int, int>> with_walker, without;
  const PipelineStats stats = map_straight_ahead(
      [&](Frame& f) {
        const double r = walker_range(f.stamp_s);
        if (r < 0.5) return;
        const double bin = r / f.profile.bin_m;
        const std::complex<double> a = std::polar(0.2, -4.0 * M_PI * r / lambda);
        for (auto* s : {&f.profile.rx1_up, &f.profile.rx1_down, &f.profile.rx2_up, &f.profile.rx2_down})
          add_tone(*s, bin, a);
      },
      &with_walker);
  map_straight_ahead([](Frame&) {}, &without);
  EXPECT_GE(stats.doppler.dynamic_tracks, 1);
  EXPECT_GT(stats.doppler.suppressed_dynamic, 10);
  std::size_t extra = 0;
  for (const auto& key : with_walker) extra += without.count(key) ? 0 : 1;
  EXPECT_LE(extra, 3u) << "voxels added by the walker: " << extra;
}

TEST(ForwardTracks, TwoSidedCansLeaveNoMirrorGhosts) {
  const std::string scene = kScenes + "forward_two_sided.yaml";
  const RunResult r = map_forward(scene);
  ASSERT_TRUE(r.quality);
  const int ghosts = mirror_ghost_cells(r.slice, load_scene(scene).objects, 0.0);
  std::printf("two-sided: precision %.3f recall %.3f, ghost cells %d, tracks decided %ld undecided %ld\n",
              r.quality->precision, r.quality->recall, ghosts, count(r, "side_tracks_decided"),
              count(r, "side_tracks_undecided"));
  EXPECT_EQ(ghosts, 0);
  for (const ObjectQuality& o : r.quality->objects) EXPECT_TRUE(o.found) << o.name;
  EXPECT_GE(r.quality->precision, 0.85);
}

TEST(ForwardTracks, UndecidedTracksAreSplitOrSkippedAsConfigured) {
  // A decision threshold no track reaches: every track ends undecided.
  const std::string scene = kScenes + "forward_two_sided.yaml";
  const RunResult skip = map_forward(
      scene, {"geometry.side_decision_llr=1000", "geometry.side_doa_sigma_deg=45", "geometry.unknown_side=skip"});
  EXPECT_EQ(count(skip, "side_tracks_decided"), 0);
  EXPECT_GT(count(skip, "side_tracks_undecided"), 5);
  EXPECT_EQ(count(skip, "mapped"), 0);
  // Split: both mirror points only for reflectors on the path line (none here: every can is
  // 0.35 m or more off it), or everywhere with a wide enough margin.
  const RunResult split = map_forward(
      scene, {"geometry.side_decision_llr=1000", "geometry.side_doa_sigma_deg=45", "geometry.unknown_side=split"});
  EXPECT_EQ(count(split, "mapped"), 0);
  EXPECT_GT(count(split, "rejected_ambiguous_side"), 100);
  const RunResult wide =
      map_forward(scene, {"geometry.side_decision_llr=1000", "geometry.side_doa_sigma_deg=45",
                          "geometry.unknown_side=split", "geometry.undecided_split_max_offset_m=10"});
  EXPECT_GT(count(wide, "mapped"), 100);
  EXPECT_EQ(count(wide, "side_left") + count(wide, "side_right"), 0);
}

TEST(ForwardTracks, WeakDoaLeavesNoMirrorGhostsWhenTracksDecide) {
  // As in the thesis recordings, many detections too weak for a DOA (doppler.doa_min_snr_db
  // raised to 25 dB): each split on its own puts half a hit on both sides, and the halves add
  // up past the occupancy threshold on the mirror side; the track's decision puts them on its side.
  const std::string scene = kScenes + "forward_two_sided.yaml";
  const auto objects = load_scene(scene).objects;
  const RunResult per_track = map_forward(scene, {"doppler.doa_min_snr_db=25"});
  const RunResult per_detection = map_forward(scene, {"doppler.doa_min_snr_db=25", "geometry.side_decision=detection"});
  const int ghosts = mirror_ghost_cells(per_track.slice, objects, 0.0);
  const int ghosts_per_detection = mirror_ghost_cells(per_detection.slice, objects, 0.0);
  std::printf("weak DOA: ghost cells per track %d, per detection %d\n", ghosts, ghosts_per_detection);
  EXPECT_GT(ghosts_per_detection, 10);  // the failure the per-track decision removes
  EXPECT_EQ(ghosts, 0);
  for (const ObjectQuality& o : per_track.quality->objects) EXPECT_TRUE(o.found) << o.name;
}

// A random two-sided layout: `n` cans at least 0.6 m apart, 0.3-1.0 m off the path, 1-4.5 m
// ahead; the robot drives 4 m at 0.1-0.3 m/s.
std::string random_layout(std::uint64_t seed, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(1.0, 4.5), uy(0.3, 1.0), speed(0.1, 0.3);
  std::bernoulli_distribution left(0.5);
  std::vector<Vec2> cans;
  while (static_cast<int>(cans.size()) < n) {
    const Vec2 c(ux(rng), left(rng) ? uy(rng) : -uy(rng));
    bool clear = true;
    for (const Vec2& o : cans) clear = clear && (o - c).norm() >= 0.6;
    if (clear) cans.push_back(c);
  }
  std::ostringstream s;
  s << "name: random_" << seed << "\nobjects:\n";
  for (std::size_t i = 0; i < cans.size(); ++i)
    s << "  - {type: cylinder, name: can_" << i << ", x: " << cans[i].x() << ", y: " << cans[i].y()
      << ", radius_m: 0.033, z_min_m: 0.0, z_max_m: 0.6, material: metal}\n";
  s << "trajectory:\n  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}\n  segments:\n"
    << "    - {type: straight, length_m: 4.0, speed_mps: " << speed(rng) << "}\n";
  return s.str();
}

TEST(ForwardTracks, RandomTwoSidedLayoutsLeaveNoMirrorGhosts) {
  int found = 0, objects = 0, ghosts = 0;
  for (std::uint64_t seed : {11u, 12u, 13u, 14u}) {
    const std::string path = std::string(OMNI_BINARY_DIR) + "/forward_random_" + std::to_string(seed) + ".yaml";
    std::ofstream(path) << random_layout(seed, 5);
    const RunResult r = map_forward(path, {"sim.seed=" + std::to_string(seed)});
    ASSERT_TRUE(r.quality);
    const int g = mirror_ghost_cells(r.slice, load_scene(path).objects, 0.0);
    int f = 0;
    for (const ObjectQuality& o : r.quality->objects) f += o.found ? 1 : 0;
    std::printf("layout %lu: precision %.3f, found %d of %zu, ghost cells %d\n", static_cast<unsigned long>(seed),
                r.quality->precision, f, r.quality->objects.size(), g);
    found += f;
    objects += static_cast<int>(r.quality->objects.size());
    ghosts += g;
    EXPECT_GE(r.quality->precision, 0.8) << "layout " << seed;
  }
  EXPECT_EQ(ghosts, 0);
  EXPECT_GE(found, objects - 1);
}

}  // namespace
}  // namespace omni
