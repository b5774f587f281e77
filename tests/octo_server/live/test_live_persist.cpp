// Persistence of the live map: resuming a saved .ot, clearing a box, in-memory export bytes equal
// to the files, shared snapshots (one copy per version, whole versions under concurrent
// writes), saves confined to the map folder, all-or-nothing saves, and autosaves.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "octo_server/config/loader.hpp"
#include "octo_server/export/atomic_file.hpp"
#include "octo_server/export/exports.hpp"
#include "octo_server/export/hit_views_file.hpp"
#include "octo_server/export/map_resume.hpp"
#include "octo_server/live/map.hpp"
#include "octo_server/live/saver.hpp"
#include "octo_server/pipeline/pipeline.hpp"
#include "octo_server/run/source_factory.hpp"
#include "support/octree_compare.hpp"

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
    MappingPipeline pipeline(pipeline_options(c), map);
    for (int i = 0; i < n; ++i)
      if (auto f = source->next()) pipeline.process(*f);
    pipeline.finish();
  }

  fs::path dir_;
  AppConfig config_;
};

// Yields until pred() holds or a generous 60 s have passed; false then (the test fails, not hangs).
template <class Pred>
bool yield_until(Pred pred) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!pred()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::yield();
  }
  return true;
}

TEST_F(Persist, ResumedMapEqualsTheSavedOneAndContinuesTheSame) {
  RadarMap original(config_.map);
  map_sweeps(original, 1, 1000);
  ASSERT_GT(original.tree().size(), 50u);
  export_ot(original.tree(), dir_ / "first.ot");
  {  // the hit directions a save writes beside the .ot (export_all)
    std::ofstream views(dir_ / "first_views.bin", std::ios::binary);
    views << hit_views_bytes(original);
  }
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
  const MapSnapshot snap = live.shared_snapshot();
  EXPECT_EQ(bt_bytes(snap.map->tree()), live.read([](const RadarMap& m) { return bt_bytes(m.tree()); }));
  live.write([](RadarMap& m) { m.clear(); });
  EXPECT_GT(snap.map->tree().size(), 50u);
  EXPECT_GT(snap.copy_ms, 0.0);  // a copy was made (and timed)
  EXPECT_EQ(live.last_snapshot_ms(), snap.copy_ms);
}

TEST_F(Persist, SharedSnapshotIsReusedUntilTheMapChanges) {
  LiveMap live(std::make_unique<RadarMap>(config_.map));
  live.write([&](RadarMap& m) { map_sweeps(m, 1, 600); });
  const MapSnapshot a = live.shared_snapshot();
  const MapSnapshot b = live.shared_snapshot();
  EXPECT_EQ(a.map, b.map);  // the same copy
  EXPECT_EQ(a.version, live.version());
  EXPECT_GT(a.copy_ms, 0.0);
  EXPECT_EQ(b.copy_ms, 0.0);
  EXPECT_EQ(live.snapshot_counts().copies, 1);
  EXPECT_EQ(live.snapshot_counts().reuses, 1);
  const double copy_ms = live.last_snapshot_ms();
  EXPECT_EQ(copy_ms, a.copy_ms);  // a reuse does not change it

  live.write([](RadarMap& m) { m.add_evidence(Vec3(3.01, -2.01, 0.11), 1.0, 1.0f); });
  const MapSnapshot c = live.shared_snapshot();
  EXPECT_NE(c.map, a.map);
  EXPECT_EQ(c.version, a.version + 1);
  EXPECT_EQ(c.map->n_updates(), a.map->n_updates() + 1);
  EXPECT_NE(c.map->tree().search(3.01, -2.01, 0.11), nullptr);
  EXPECT_EQ(a.map->tree().search(3.01, -2.01, 0.11), nullptr);  // the old copy is unchanged
  EXPECT_EQ(live.snapshot_counts().copies, 2);

  // A save reuses the snapshot an export took.
  MapSaver saver(config_, live, [](const RadarMap&, const SliceGrid&) { return nlohmann::json::object(); });
  const SaveResult r = saver.save(saver.default_prefix());
  EXPECT_EQ(r.snapshot_ms, 0.0);
  EXPECT_EQ(r.map_version, c.version);
  EXPECT_EQ(live.snapshot_counts().copies, 2);
  EXPECT_EQ(live.snapshot_counts().reuses, 2);
}

TEST_F(Persist, ConcurrentReadersGetWholeVersions) {
  // Write k adds kPerWrite isolated voxels (0.1 m apart: separate leaves), so a snapshot of
  // version v holds exactly v * kPerWrite updates and leaves, the last one written by write v.
  constexpr int kWrites = 300, kPerWrite = 20, kReaders = 4;
  const auto voxel = [](int i) { return Vec3(0.1 * (i % 60) + 0.01, 0.1 * (i / 60) + 0.01, 0.11); };
  LiveMap live(std::make_unique<RadarMap>(config_.map));
  std::atomic<bool> done{false};
  std::atomic<long> calls{0};
  std::mutex failures_mutex;
  std::vector<std::string> failures;
  const auto reader = [&] {
    unsigned long last_version = 0;
    while (!done.load()) {
      const MapSnapshot s = live.shared_snapshot();
      calls.fetch_add(1);
      const std::size_t expected = s.version * kPerWrite;
      const Vec3 last = voxel(static_cast<int>(expected) - 1);
      const bool last_ok = s.version == 0 || s.map->tree().search(last.x(), last.y(), last.z()) != nullptr;
      if (s.map->n_updates() != expected || s.map->tree().getNumLeafNodes() != expected || !last_ok ||
          s.version < last_version) {
        std::lock_guard lock(failures_mutex);
        failures.push_back("version " + std::to_string(s.version) + ": " + std::to_string(s.map->n_updates()) +
                           " updates, " + std::to_string(s.map->tree().getNumLeafNodes()) + " leaves");
      }
      last_version = s.version;
    }
  };
  std::vector<std::thread> readers;
  for (int i = 0; i < kReaders; ++i) readers.emplace_back(reader);
  EXPECT_TRUE(yield_until([&] { return calls.load() >= kReaders; }));  // readers are running
  for (int k = 0; k < kWrites; ++k) {
    live.write([&](RadarMap& m) {
      for (int j = 0; j < kPerWrite; ++j) m.add_evidence(voxel(k * kPerWrite + j), 1.0, 1.0f);
    });
    if (k % 10 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));  // let readers in
  }
  EXPECT_TRUE(yield_until([&] { return calls.load() >= 50; }));
  done = true;
  for (std::thread& t : readers) t.join();
  EXPECT_TRUE(failures.empty()) << failures.size() << " torn snapshots, first: " << failures.front();
  const SnapshotCounts n = live.snapshot_counts();
  EXPECT_EQ(n.copies + n.reuses, calls.load());
  EXPECT_LE(n.copies, kWrites + 1);  // at most one copy per version
  EXPECT_GT(n.reuses, 0);
  const MapSnapshot final_snap = live.shared_snapshot();
  EXPECT_EQ(final_snap.map->n_updates(), static_cast<std::size_t>(kWrites * kPerWrite));
}

TEST_F(Persist, SaveNamesStayInsideTheMapFolder) {
  LiveMap live(std::make_unique<RadarMap>(config_.map));
  MapSaver saver(config_, live, [](const RadarMap&, const SliceGrid&) { return nlohmann::json::object(); });
  fs::create_directories(dir_ / "sub");
  EXPECT_EQ(saver.confined_prefix("run-2_a.b"), (dir_ / "run-2_a.b").string());
  EXPECT_EQ(saver.confined_prefix("sub/run"), (dir_ / "sub" / "run").string());
  fs::create_directory_symlink("/tmp", dir_ / "escape");
  for (const char* bad :
       {"", "/etc/passwd", "../up", "sub/../../up", "a//b", "sub/", ".", "has space", "missing/run", "escape/run"})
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
  for (int i = 0; i < 400 && saver.status().autosaves == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  saver.stop_autosave();
  EXPECT_GE(saver.status().autosaves, 1);
  const std::unique_ptr<RadarMap> saved = load_map_ot(config_.out_prefix + ".ot", config_.map);
  EXPECT_EQ(test::octree_difference(saved->tree(), live.unguarded().tree()), "");
}

bool has_temp_files(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
  return false;
}

TEST_F(Persist, SaveReportNamesTheVersionAndAFailedSaveKeepsThePreviousOne) {
  LiveMap live(std::make_unique<RadarMap>(config_.map));
  live.write([&](RadarMap& m) { map_sweeps(m, 1, 300); });
  MapSaver saver(config_, live, [](const RadarMap& m, const SliceGrid&) {
    return nlohmann::json{{"updates", m.n_updates()}};
  });
  const std::string prefix = saver.default_prefix();
  const SaveResult first = saver.save(prefix);
  const nlohmann::json report = nlohmann::json::parse(read_file(prefix + "_report.json"));
  EXPECT_EQ(report["save"]["id"], first.save_id);
  EXPECT_EQ(report["save"]["map_version"], live.version());
  EXPECT_EQ(first.map_version, live.version());
  for (const nlohmann::json& f : report["save"]["files"])
    EXPECT_EQ(f["bytes"].get<std::uintmax_t>(), fs::file_size(dir_ / f["name"].get<std::string>())) << f;

  std::map<std::string, std::string> before;
  for (const char* suffix : {".bt", ".ot", ".pcd", "_slice.yaml", "_report.json"})
    before[suffix] = read_file(prefix + suffix);
  fs::remove(prefix + "_slice.pgm");
  fs::create_directories(prefix + "_slice.pgm/keep");  // the 4th file cannot be replaced, not even as root
  live.write([&](RadarMap& m) { map_sweeps(m, 2, 300); });
  try {
    saver.save(prefix);
    FAIL() << "no ExportError";
  } catch (const ExportError& e) {
    EXPECT_NE(std::string(e.what()).find("live_slice.pgm"), std::string::npos) << e.what();
  }
  for (const auto& [suffix, bytes] : before) EXPECT_EQ(read_file(prefix + suffix), bytes) << suffix;
  EXPECT_FALSE(has_temp_files(dir_));
  const SaverStatus st = saver.status();
  EXPECT_EQ(st.saves, 1);
  EXPECT_EQ(st.failures, 1);
  EXPECT_NE(st.last_error.find("live_slice.pgm"), std::string::npos) << st.last_error;
}

}  // namespace
}  // namespace omni
