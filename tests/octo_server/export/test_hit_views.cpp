// Hit directions and the miss view cone (map.miss_view_cone_deg), and PREFIX_views.bin.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "octo_server/export/exports.hpp"
#include "octo_server/export/hit_views_file.hpp"
#include "octo_server/export/map_resume.hpp"
#include "octo_server/map/radar_map.hpp"
#include "octo_server/map/slice.hpp"

namespace omni {
namespace {

MapOptions cone(double deg) {
  MapOptions o;
  o.miss_view_cone_deg = deg;
  return o;
}

Vec3 dir_deg(double azimuth_deg) {
  const double a = azimuth_deg * M_PI / 180.0;
  return {std::cos(a), std::sin(a), 0.0};
}

double log_odds(const RadarMap& m, const Vec3& p) {
  const octomap::OcTreeNode* n = m.tree().search(p.x(), p.y(), p.z());
  return n ? n->getLogOdds() : std::nan("");
}

const Vec3 kVoxel(1.01, 2.01, 0.11);

// TEST_P over the angle between the hit direction and the miss direction: a miss within the
// cone lowers the voxel, one outside it leaves it as the hit made it.
class ViewCone : public ::testing::TestWithParam<double> {};

TEST_P(ViewCone, MissCountsOnlyWithinTheConeOfAHitDirection) {
  const double cone_deg = 60.0;
  const double off_deg = GetParam();
  RadarMap map(cone(cone_deg));
  map.add_evidence(kVoxel, 1.0, 1.0f, dir_deg(90.0) * 3.0);  // any length
  const double after_hit = log_odds(map, kVoxel);
  const bool applied = map.add_miss(kVoxel, 1.0, dir_deg(90.0 + off_deg));
  EXPECT_EQ(applied, off_deg <= cone_deg - 0.5);
  if (applied) {
    EXPECT_LT(log_odds(map, kVoxel), after_hit);
    EXPECT_EQ(map.n_misses_out_of_view(), 0u);
  } else {
    EXPECT_FLOAT_EQ(log_odds(map, kVoxel), after_hit);
    EXPECT_EQ(map.n_misses_out_of_view(), 1u);
  }
}

INSTANTIATE_TEST_SUITE_P(Angles, ViewCone, ::testing::Values(0.0, 20.0, 45.0, 59.0, 61.0, 75.0, 90.0, 135.0, 180.0));

// The default cone is about the backscatter lobe of a flat patch one voxel wide: at 60 GHz
// (lambda 5.0 mm) and the default 2.5 cm voxel, asin(lambda / 2 w) = 5.7 deg. A miss looking
// at a hit voxel from 5 deg off its hit direction counts; one from 12 deg off, where a flat
// patch sends no echo back, does not.
TEST(HitViews, TheDefaultConeIsAFlatPatchsBackscatterLobe) {
  const MapOptions defaults;
  const double lobe_deg = std::asin(299792458.0 / 60e9 / (2.0 * defaults.resolution_m)) * 180.0 / M_PI;
  EXPECT_NEAR(lobe_deg, 5.73, 0.01);
  EXPECT_GE(defaults.miss_view_cone_deg, lobe_deg);
  EXPECT_LE(defaults.miss_view_cone_deg, 2.0 * lobe_deg);
  RadarMap map(defaults);
  map.add_evidence(kVoxel, 1.0, 1.0f, dir_deg(90.0));
  EXPECT_FALSE(map.add_miss(kVoxel, 1.0, dir_deg(102.0)));
  EXPECT_FALSE(map.add_miss(kVoxel, 1.0, dir_deg(78.0)));
  EXPECT_TRUE(map.add_miss(kVoxel, 1.0, dir_deg(95.0)));
  EXPECT_EQ(map.n_misses_out_of_view(), 2u);
}

TEST(HitViews, ConeOf180CountsEveryMissAndKeepsNoDirections) {
  RadarMap map(cone(180.0));
  map.add_evidence(kVoxel, 1.0, 1.0f, dir_deg(90.0));
  EXPECT_TRUE(map.add_miss(kVoxel, 1.0, dir_deg(-90.0)));
  EXPECT_TRUE(map.all_hit_views().empty());
}

TEST(HitViews, VoxelsNeverHitTakeEveryMiss) {
  RadarMap map(cone(30.0));
  EXPECT_TRUE(map.add_miss(kVoxel, 1.0, dir_deg(0.0)));
  EXPECT_TRUE(map.add_miss(kVoxel, 1.0, dir_deg(170.0)));
  EXPECT_LT(log_odds(map, kVoxel), 0.0);
}

TEST(HitViews, FirstHitStartsFromThePriorAfterEarlierMisses) {
  RadarMap freed_first(cone(60.0)), hit_only(cone(60.0));
  for (int i = 0; i < 5; ++i) freed_first.add_miss(kVoxel, 1.0, dir_deg(0.0));
  ASSERT_LT(log_odds(freed_first, kVoxel), -1.0);
  freed_first.add_evidence(kVoxel, 1.0, 1.0f, dir_deg(90.0));
  hit_only.add_evidence(kVoxel, 1.0, 1.0f, dir_deg(90.0));
  EXPECT_FLOAT_EQ(log_odds(freed_first, kVoxel), log_odds(hit_only, kVoxel));
  // Later misses from the hit's side count again.
  EXPECT_TRUE(freed_first.add_miss(kVoxel, 1.0, dir_deg(100.0)));
  // With a cone of 180 (no directions) the misses are kept, as plain OctoMap would.
  RadarMap plain(cone(180.0));
  for (int i = 0; i < 5; ++i) plain.add_miss(kVoxel, 1.0, dir_deg(0.0));
  plain.add_evidence(kVoxel, 1.0, 1.0f, dir_deg(90.0));
  EXPECT_LT(log_odds(plain, kVoxel), 0.0);
}

TEST(HitViews, NearbyDirectionsMergeAndAFullSetReplacesTheNearest) {
  RadarMap map(cone(40.0));  // merge within 20 deg
  const octomap::OcTreeKey key = map.tree().coordToKey(kVoxel.x(), kVoxel.y(), kVoxel.z());
  map.add_evidence(kVoxel, 1.0, 1.0f, dir_deg(0.0));
  map.add_evidence(kVoxel, 1.0, 1.0f, dir_deg(10.0));  // merged
  EXPECT_EQ(map.hit_views(key).size(), 1u);
  map.add_evidence(kVoxel, 1.0, 1.0f, dir_deg(90.0));
  map.add_evidence(kVoxel, 1.0, 1.0f, dir_deg(180.0));
  map.add_evidence(kVoxel, 1.0, 1.0f, dir_deg(270.0));
  ASSERT_EQ(map.hit_views(key).size(), 4u);
  map.add_evidence(kVoxel, 1.0, 1.0f, dir_deg(130.0));  // replaces its nearest, 90 or 180
  const auto views = map.hit_views(key);
  ASSERT_EQ(views.size(), 4u);
  int near_130 = 0;
  for (const Eigen::Vector3f& v : views) {
    EXPECT_NEAR(v.norm(), 1.0f, 1e-6f);
    if (v.dot(dir_deg(130.0).cast<float>()) > std::cos(1e-3)) ++near_130;
  }
  EXPECT_EQ(near_130, 1);
  // A second sensor's direction without evidence.
  RadarMap two(cone(40.0));
  two.add_evidence(kVoxel, 1.0, 1.0f, dir_deg(0.0));
  two.add_hit_view(kVoxel, dir_deg(90.0));
  EXPECT_EQ(two.hit_views(key).size(), 2u);
  EXPECT_TRUE(two.add_miss(kVoxel, 1.0, dir_deg(100.0)));
}

TEST(HitViews, ZeroOrNonFiniteDirectionsAreNotRemembered) {
  RadarMap map(cone(30.0));
  map.add_evidence(kVoxel, 1.0, 1.0f, Vec3::Zero());
  map.add_evidence(kVoxel, 1.0, 1.0f, Vec3(std::nan(""), 0.0, 0.0));
  EXPECT_TRUE(map.all_hit_views().empty());
  map.add_evidence(kVoxel, 1.0, 1.0f, dir_deg(0.0));
  EXPECT_TRUE(map.add_miss(kVoxel, 1.0, Vec3::Zero()));  // no direction: the miss counts
}

TEST(HitViews, ClearAndClearBoxForgetDirections) {
  RadarMap map(cone(30.0));
  map.add_evidence(kVoxel, 1.0, 1.0f, dir_deg(0.0));
  map.add_evidence(Vec3(5.01, 5.01, 0.11), 1.0, 1.0f, dir_deg(0.0));
  map.clear_box(Vec3(0.9, 1.9, 0.0), Vec3(1.1, 2.1, 0.2));
  EXPECT_EQ(map.all_hit_views().size(), 1u);
  map.clear();
  EXPECT_TRUE(map.all_hit_views().empty());
  EXPECT_EQ(map.n_misses_out_of_view(), 0u);
}

TEST(HitViews, ConeOutsideItsRangeIsRefusedNamingTheKey) {
  for (double bad : {0.0, -10.0, 180.5, std::nan("")}) {
    try {
      RadarMap map(cone(bad));
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("map.miss_view_cone_deg"), std::string::npos) << e.what();
    }
  }
}

RadarMap sample_map() {
  RadarMap map(cone(60.0));
  for (int i = 0; i < 50; ++i) {
    const Vec3 p(0.01 + 0.025 * i, 1.0 + 0.01 * i, 0.11);
    map.add_evidence(p, 1.0, 2.0f, dir_deg(3.0 * i));
    if (i % 3 == 0) map.add_evidence(p, 1.0, 2.0f, dir_deg(3.0 * i + 90.0));
  }
  return map;
}

TEST(HitViewsFile, RoundTripGivesTheSameDirectionsAndTheSameBytes) {
  const RadarMap map = sample_map();
  const std::string bytes = hit_views_bytes(map);
  RadarMap back(cone(60.0));
  load_hit_views(bytes, "views.bin", back);
  ASSERT_EQ(back.all_hit_views().size(), map.all_hit_views().size());
  for (const auto& [key, v] : map.all_hit_views()) {
    const auto got = back.hit_views(key);
    ASSERT_EQ(static_cast<int>(got.size()), v.n);
    for (int i = 0; i < v.n; ++i) EXPECT_TRUE(got[i].isApprox(v.dir[i]));
  }
  EXPECT_EQ(hit_views_bytes(back), bytes);
}

TEST(HitViewsFile, DamageIsReportedWithTheByteOffsetAndChangesNothing) {
  const std::string good = hit_views_bytes(sample_map());
  const auto fails = [](const std::string& bytes, const std::string& expect) {
    RadarMap map(cone(60.0));
    try {
      load_hit_views(bytes, "maps/x_views.bin", map);
      ADD_FAILURE() << "accepted: " << expect;
    } catch (const HitViewsError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("maps/x_views.bin"), std::string::npos) << what;
      EXPECT_NE(what.find(expect), std::string::npos) << what;
    }
    EXPECT_TRUE(map.all_hit_views().empty());
  };
  fails("nonsense", "byte 0");
  fails(good.substr(0, good.size() - 3), "truncated at byte");
  fails(good + "x", "data after the last");
  std::string bad_count = good;
  bad_count[17 + 8 + 8 + 6] = 9;  // first record's direction count
  fails(bad_count, "byte 39: 9 directions");
  RadarMap other_res([] {
    MapOptions o;
    o.resolution_m = 0.05;
    return o;
  }());
  EXPECT_THROW(load_hit_views(good, "x", other_res), HitViewsError);
}

TEST(HitViewsFile, ResumeLoadsTheDirectionsSavedBesideTheOt) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("omni_views_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string prefix = (dir / "m").string();
  const RadarMap map = sample_map();
  export_all(map, make_slice(map.tree(), 0.0, 0.5), map.options(), prefix, nullptr);
  ASSERT_TRUE(std::filesystem::exists(prefix + "_views.bin"));
  const std::unique_ptr<RadarMap> back = load_map_ot(prefix + ".ot", map.options());
  EXPECT_EQ(hit_views_bytes(*back), hit_views_bytes(map));
  // A damaged views file stops the resume, naming it.
  { std::ofstream(prefix + "_views.bin", std::ios::binary | std::ios::trunc) << "omni-hit-views 1\n12"; }
  try {
    load_map_ot(prefix + ".ot", map.options());
    ADD_FAILURE();
  } catch (const MapLoadError& e) {
    EXPECT_NE(std::string(e.what()).find("m_views.bin"), std::string::npos) << e.what();
  }
  // Without one, the map resumes with no directions.
  std::filesystem::remove(prefix + "_views.bin");
  EXPECT_TRUE(load_map_ot(prefix + ".ot", map.options())->all_hit_views().empty());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace omni
