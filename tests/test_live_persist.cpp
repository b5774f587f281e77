// Persistence of the live map: resuming a saved .ot, clearing a box, in-memory export bytes equal
// to the files, saves confined to the map folder, and autosaves.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "octo_server/config_loader.hpp"
#include "octo_server/exports.hpp"
#include "octo_server/live_map.hpp"
#include "octo_server/live_saver.hpp"
#include "octo_server/map_resume.hpp"
#include "octo_server/pipeline.hpp"
#include "octo_server/source_factory.hpp"
#include "octree_compare.hpp"

namespace omni {
namespace {

namespace fs = std::filesystem;
const std::string kRoot = OMNI_SOURCE_DIR;

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Persist : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("omni_persist_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    config_ = load_config(kRoot + "/config/default.yaml", {"output.prefix=" + (dir_ / "live").string()});
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Maps the first `n` sweeps of the default scene with seed `seed` into `map`.
  void map_sweeps(RadarMap& map, std::uint64_t seed, int n) {
    AppConfig c = config_;
    c.sim.seed = seed;
    auto source = open_source(c.source_uri, c);
    MappingPipeline pipeline(c, map);
    for (int i = 0; i < n; ++i)
      if (auto f = source->next()) pipeline.process(*f);
    pipeline.finish();
  }

  fs::path dir_;
  AppConfig config_;
};

TEST_F(Persist, ResumedMapEqualsTheSavedOneAndContinuesTheSame) {
  RadarMap original(config_.map);
  map_sweeps(original, 1, 1000);
  ASSERT_GT(original.tree().size(), 50u);
  export_ot(original.tree(), dir_ / "first.ot");
  std::unique_ptr<RadarMap> resumed = load_map_ot(dir_ / "first.ot", config_.map);
  EXPECT_EQ(test::octree_difference(original.tree(), resumed->tree()), "");
  // Mapping more on top of the resumed map gives what mapping on the original gives.
  map_sweeps(original, 2, 1000);
  map_sweeps(*resumed, 2, 1000);
  EXPECT_EQ(test::octree_difference(original.tree(), resumed->tree()), "");
}

TEST_F(Persist, ResumeRejectsMissingForeignAndMismatchedFiles) {
  RadarMap map(config_.map);
  map_sweeps(map, 1, 300);
  export_ot(map.tree(), dir_ / "m.ot");
  export_bt(map.tree(), dir_ / "m.bt");
  auto message = [&](const fs::path& p, const MapOptions& o) {
    try {
      load_map_ot(p, o);
    } catch (const MapLoadError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(dir_ / "none.ot", config_.map).find("no such file"), std::string::npos);
  EXPECT_NE(message(dir_ / "m.bt", config_.map).find("not a readable OctoMap .ot file"), std::string::npos);
  MapOptions coarse = config_.map;
  coarse.resolution_m = 0.05;
  EXPECT_NE(message(dir_ / "m.ot", coarse).find("map.resolution_m"), std::string::npos);
}

TEST_F(Persist, ClearBoxFreesTheVoxelsInsideOnly) {
  RadarMap map(config_.map);
  for (double x = 0.0; x < 1.0; x += 0.025) map.add_evidence(Vec3(x + 0.01, 0.51, 0.11), 1.0, 2.0f);
  const auto occupied = [&](double x) {
    const octomap::OcTreeNode* n = map.tree().search(x + 0.01, 0.51, 0.11);
    return n && map.tree().isNodeOccupied(n);
  };
  ASSERT_TRUE(occupied(0.3));
  const std::size_t n = map.clear_box(Vec3(0.25, 0.4, 0.0), Vec3(0.5, 0.6, 0.2));
  EXPECT_EQ(n, 10u);  // voxel centres 0.2625 .. 0.4875
  EXPECT_FALSE(occupied(0.3));
  EXPECT_TRUE(occupied(0.2));
  EXPECT_TRUE(occupied(0.6));
  const octomap::OcTreeNode* cleared = map.tree().search(0.31, 0.51, 0.11);
  ASSERT_NE(cleared, nullptr);
  EXPECT_FLOAT_EQ(cleared->getLogOdds(), map.tree().getClampingThresMinLog());
  EXPECT_EQ(map.intensity_at(map.tree().coordToKey(0.31, 0.51, 0.11)), 0.0);
  EXPECT_THROW(map.clear_box(Vec3(1, 0, 0), Vec3(0, 1, 1)), std::invalid_argument);
}

TEST_F(Persist, ExportBytesEqualTheFiles) {
  RadarMap map(config_.map);
  map_sweeps(map, 1, 1000);
  const std::string prefix = (dir_ / "x").string();
  const SliceGrid grid = make_slice(map.tree(), config_.map.slice_z_min_m, config_.map.slice_z_max_m);
  export_all(map, grid, config_.map, prefix, nlohmann::json::object());
  EXPECT_EQ(bt_bytes(map.tree()), read_file(prefix + ".bt"));
  EXPECT_EQ(ot_bytes(map.tree()), read_file(prefix + ".ot"));
  EXPECT_EQ(pcd_bytes(map), read_file(prefix + ".pcd"));
  EXPECT_EQ(slice_pgm_bytes(grid), read_file(prefix + "_slice.pgm"));
  EXPECT_EQ(slice_yaml_text(grid, "x_slice.pgm", config_.map), read_file(prefix + "_slice.yaml"));
}

TEST_F(Persist, SnapshotIsADeepCopy) {
  LiveMap live(std::make_unique<RadarMap>(config_.map));
  live.write([&](RadarMap& m) { map_sweeps(m, 1, 600); });
  const std::unique_ptr<RadarMap> snap = live.snapshot();
  EXPECT_EQ(bt_bytes(snap->tree()), live.read([](const RadarMap& m) { return bt_bytes(m.tree()); }));
  live.write([](RadarMap& m) { m.clear(); });
  EXPECT_GT(snap->tree().size(), 50u);
  EXPECT_GE(live.last_snapshot_ms(), 0.0);
}

TEST_F(Persist, SaveNamesStayInsideTheMapFolder) {
  LiveMap live(std::make_unique<RadarMap>(config_.map));
  MapSaver saver(config_, live, [](const RadarMap&, const SliceGrid&) { return nlohmann::json::object(); });
  fs::create_directories(dir_ / "sub");
  EXPECT_EQ(saver.confined_prefix("run-2_a.b"), (dir_ / "run-2_a.b").string());
  EXPECT_EQ(saver.confined_prefix("sub/run"), (dir_ / "sub" / "run").string());
  fs::create_directory_symlink("/tmp", dir_ / "escape");
  for (const char* bad : {"", "/etc/passwd", "../up", "sub/../../up", "a//b", "sub/", ".", "has space", "missing/run", "escape/run"})
    EXPECT_THROW(saver.confined_prefix(bad), SaveNameError) << bad;
}

TEST_F(Persist, SaveWritesEveryOutputAndAutosaveFollowsChanges) {
  LiveMap live(std::make_unique<RadarMap>(config_.map));
  MapSaver saver(config_, live, [](const RadarMap& m, const SliceGrid&) {
    return nlohmann::json{{"updates", m.n_updates()}};
  });
  const SaveResult r = saver.save(saver.confined_prefix("named"));
  for (const char* suffix : {".bt", ".ot", ".pcd", "_slice.pgm", "_slice.yaml", "_report.json"})
    EXPECT_TRUE(fs::exists(r.prefix + suffix)) << suffix;
  saver.start_autosave(0.05);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(saver.status().autosaves, 0);  // nothing changed yet
  live.write([&](RadarMap& m) { map_sweeps(m, 1, 600); });
  for (int i = 0; i < 400 && saver.status().autosaves == 0; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  saver.stop_autosave();
  EXPECT_GE(saver.status().autosaves, 1);
  const std::unique_ptr<RadarMap> saved = load_map_ot(config_.out_prefix + ".ot", config_.map);
  EXPECT_EQ(test::octree_difference(saved->tree(), live.unguarded().tree()), "");
}

}  // namespace
}  // namespace omni
