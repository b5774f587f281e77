// Output files: every export read back with the library its consumers use.
#include <gtest/gtest.h>
#include <octomap/AbstractOcTree.h>
#include <octomap/OcTree.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>
#include <zlib.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <tuple>

#include "octo_server/export/atomic_file.hpp"
#include "octo_server/export/atomic_file_set.hpp"
#include "octo_server/export/exports.hpp"
#include "octo_server/map/radar_map.hpp"
#include "octo_server/map/slice.hpp"

namespace omni {
namespace {

namespace fs = std::filesystem;
using VoxelKey = std::tuple<int, int, int>;

MapOptions test_options() {
  MapOptions o;
  o.resolution_m = 0.05;
  o.slice_free_thresh = 0.196;  // nav2's trinary loader reads grey 205 as 0.196: keep it unknown
  return o;
}

// A few hundred hits on a ring and a wall, plus misses in front of them.
RadarMap make_map() {
  RadarMap map(test_options());
  for (int i = 0; i < 200; ++i) {
    const double a = 2.0 * M_PI * i / 200.0;
    map.add_evidence({1.0 + 0.3 * std::cos(a), 0.5 + 0.3 * std::sin(a), 0.2}, 1.0 + (i % 3), static_cast<float>(i % 7));
  }
  for (int i = 0; i < 150; ++i) {
    map.add_evidence({-0.5 + 0.02 * i, 2.0, 0.1}, 2.0, 3.0f);
    map.add_miss({-0.5 + 0.02 * i, 1.5, 0.1}, 1.0);
  }
  return map;
}

// Every max-depth voxel of the tree with its state (pruned leaves expanded).
std::map<VoxelKey, bool> voxel_states(const octomap::OcTree& tree) {
  std::map<VoxelKey, bool> out;
  const unsigned depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const octomap::OcTreeKey k = it.getIndexKey();
    const int n = 1 << (depth - it.getDepth());
    for (int dz = 0; dz < n; ++dz)
      for (int dy = 0; dy < n; ++dy)
        for (int dx = 0; dx < n; ++dx) out[{k[0] + dx, k[1] + dy, k[2] + dz}] = tree.isNodeOccupied(*it);
  }
  return out;
}

// Leaves with depth and exact log-odds.
std::map<std::tuple<int, int, int, unsigned>, float> leaf_log_odds(const octomap::OcTree& tree) {
  std::map<std::tuple<int, int, int, unsigned>, float> out;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) {
    const octomap::OcTreeKey k = it.getKey();
    out[{k[0], k[1], k[2], it.getDepth()}] = it->getLogOdds();
  }
  return out;
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A P5 image as width, height and row-major bytes (row 0 = top).
struct Pgm {
  int width = 0, height = 0, maxval = 0;
  std::string pixels;
};

Pgm read_pgm(const fs::path& p) {
  std::istringstream in(read_all(p));
  std::string magic;
  Pgm pgm;
  in >> magic >> pgm.width >> pgm.height >> pgm.maxval;
  EXPECT_EQ(magic, "P5");
  in.get();  // the single whitespace after maxval
  pgm.pixels.resize(static_cast<std::size_t>(pgm.width * pgm.height));
  in.read(pgm.pixels.data(), static_cast<std::streamsize>(pgm.pixels.size()));
  EXPECT_EQ(in.gcount(), static_cast<std::streamsize>(pgm.pixels.size()));
  EXPECT_EQ(in.peek(), EOF);
  return pgm;
}

// nav2 map_server's trinary loader (negate 0).
int8_t nav2_trinary(unsigned char value, double occupied_thresh, double free_thresh) {
  const double occ = 1.0 - value / 255.0;
  if (occupied_thresh < occ) return 100;
  if (occ < free_thresh) return 0;
  return -1;
}

bool has_temp_files(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
  return false;
}

class Exports : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("omni_exports_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, ec);
    fs::remove_all(dir_, ec);
  }
  std::string prefix() const { return (dir_ / "out").string(); }
  fs::path dir_;
};

TEST_F(Exports, AllFilesReadBack) {
  const RadarMap map = make_map();
  const MapOptions options = test_options();
  const SliceGrid grid = make_slice(map.tree(), 0.0, 0.5);
  const nlohmann::json report = {{"source", "test"}, {"counts", {{"mapped", 350}}}};
  const auto before = leaf_log_odds(map.tree());
  ASSERT_GT(before.size(), 100u);

  export_all(map, grid, options, prefix(), report);
  EXPECT_FALSE(has_temp_files(dir_));

  // .bt: same occupied and free voxels.
  octomap::OcTree bt(0.1);
  ASSERT_TRUE(bt.readBinary(prefix() + ".bt"));
  EXPECT_DOUBLE_EQ(bt.getResolution(), options.resolution_m);
  EXPECT_EQ(voxel_states(bt), voxel_states(map.tree()));

  // .ot: same leaves with exactly the same log-odds.
  std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(prefix() + ".ot"));
  ASSERT_TRUE(abstract);
  const auto* ot = dynamic_cast<const octomap::OcTree*>(abstract.get());
  ASSERT_NE(ot, nullptr);
  EXPECT_EQ(leaf_log_odds(*ot), before);

  // .pcd: fields and one point per occupied voxel, each with the map's intensity.
  pcl::PCLPointCloud2 cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(prefix() + ".pcd", cloud), 0);
  std::vector<std::string> names;
  for (const auto& f : cloud.fields) names.push_back(f.name);
  EXPECT_EQ(names, (std::vector<std::string>{"x", "y", "z", "occupancy", "intensity"}));
  std::size_t n_occupied = 0;
  for (const auto& [key, occupied] : voxel_states(map.tree())) n_occupied += occupied ? 1 : 0;
  ASSERT_EQ(static_cast<std::size_t>(cloud.width) * cloud.height, n_occupied);
  for (std::size_t i = 0; i < n_occupied; ++i) {
    float v[5];
    for (int f = 0; f < 5; ++f) {
      std::memcpy(&v[f], &cloud.data[i * cloud.point_step + cloud.fields[f].offset], sizeof(float));
    }
    const octomap::OcTreeKey key = map.tree().coordToKey(v[0], v[1], v[2]);
    const octomap::OcTreeNode* node = map.tree().search(key);
    ASSERT_NE(node, nullptr);
    EXPECT_TRUE(map.tree().isNodeOccupied(node));
    EXPECT_FLOAT_EQ(v[3], static_cast<float>(node->getOccupancy()));
    EXPECT_FLOAT_EQ(v[4], static_cast<float>(map.intensity_at(key)));
  }

  // Slice: YAML keys and the image decoded with nav2's trinary rules give the grid back.
  const YAML::Node yaml = YAML::LoadFile(prefix() + "_slice.yaml");
  EXPECT_EQ(yaml["image"].as<std::string>(), "out_slice.pgm");
  EXPECT_DOUBLE_EQ(yaml["resolution"].as<double>(), grid.resolution_m);
  const auto origin = yaml["origin"].as<std::vector<double>>();
  ASSERT_EQ(origin.size(), 3u);
  EXPECT_DOUBLE_EQ(origin[0], grid.origin_x_m);
  EXPECT_DOUBLE_EQ(origin[1], grid.origin_y_m);
  EXPECT_EQ(origin[2], 0.0);
  EXPECT_EQ(yaml["negate"].as<int>(), 0);
  EXPECT_EQ(yaml["mode"].as<std::string>(), "trinary");
  const double occ_th = yaml["occupied_thresh"].as<double>();
  const double free_th = yaml["free_thresh"].as<double>();
  EXPECT_DOUBLE_EQ(occ_th, options.slice_occupied_thresh);
  EXPECT_DOUBLE_EQ(free_th, options.slice_free_thresh);

  const Pgm pgm = read_pgm(dir_ / yaml["image"].as<std::string>());
  ASSERT_EQ(pgm.width, grid.width);
  ASSERT_EQ(pgm.height, grid.height);
  EXPECT_EQ(pgm.maxval, 255);
  std::vector<int8_t> decoded(grid.cells.size());
  for (int row = 0; row < pgm.height; ++row) {
    for (int ix = 0; ix < pgm.width; ++ix) {
      const auto value = static_cast<unsigned char>(pgm.pixels[static_cast<std::size_t>(row * pgm.width + ix)]);
      decoded[static_cast<std::size_t>((pgm.height - 1 - row) * pgm.width + ix)] = nav2_trinary(value, occ_th, free_th);
    }
  }
  EXPECT_EQ(decoded, grid.cells);
  std::set<int8_t> kinds(grid.cells.begin(), grid.cells.end());
  EXPECT_EQ(kinds, (std::set<int8_t>{-1, 0, 100}));  // all three states were exercised

  nlohmann::json written = nlohmann::json::parse(read_all(prefix() + "_report.json"));
  ASSERT_TRUE(written.contains("save"));
  written.erase("save");
  EXPECT_EQ(written, report);
  EXPECT_EQ(leaf_log_odds(map.tree()), before);  // the live tree was not pruned or thresholded
}

TEST_F(Exports, SliceRowZeroIsTheHighestY) {
  SliceGrid grid;
  grid.resolution_m = 0.1;
  grid.origin_x_m = -1.0;
  grid.origin_y_m = 2.0;
  grid.width = 2;
  grid.height = 3;
  grid.cells = {100, 0,     // iy = 0 (lowest y)
                -1,  -1,    // iy = 1
                0,   100};  // iy = 2 (highest y)
  export_slice(grid, dir_ / "s.pgm", dir_ / "s.yaml", test_options());
  const Pgm pgm = read_pgm(dir_ / "s.pgm");
  EXPECT_EQ(pgm.pixels, std::string("\xFE\x00\xCD\xCD\x00\xFE", 6));
  const YAML::Node yaml = YAML::LoadFile((dir_ / "s.yaml").string());
  EXPECT_EQ(yaml["origin"].as<std::vector<double>>(), (std::vector<double>{-1.0, 2.0, 0.0}));
}

TEST_F(Exports, EmptyMapStillWritesValidFiles) {
  const RadarMap map(test_options());
  const SliceGrid grid = make_slice(map.tree(), 0.0, 0.5);
  ASSERT_TRUE(grid.empty());
  export_all(map, grid, test_options(), prefix(), nlohmann::json::object());

  const Pgm pgm = read_pgm(prefix() + "_slice.pgm");
  EXPECT_EQ(pgm.width, 1);
  EXPECT_EQ(pgm.height, 1);
  EXPECT_EQ(static_cast<unsigned char>(pgm.pixels[0]), kPgmUnknown);
  EXPECT_DOUBLE_EQ(YAML::LoadFile(prefix() + "_slice.yaml")["resolution"].as<double>(), 0.05);
  pcl::PCLPointCloud2 cloud;
  EXPECT_EQ(pcl::io::loadPCDFile(prefix() + ".pcd", cloud), 0);
  EXPECT_EQ(cloud.width * cloud.height, 0u);
  std::unique_ptr<octomap::AbstractOcTree> ot(octomap::AbstractOcTree::read(prefix() + ".ot"));
  ASSERT_TRUE(ot);
  EXPECT_EQ(ot->size(), 0u);
  octomap::OcTree bt(0.1);
  EXPECT_TRUE(bt.readBinary(prefix() + ".bt"));
  EXPECT_EQ(bt.size(), 0u);
  EXPECT_TRUE(nlohmann::json::parse(read_all(prefix() + "_report.json")).is_object());
}

TEST_F(Exports, MissingDirectoryThrowsNamingThePath) {
  const RadarMap map = make_map();
  const std::string bad = (dir_ / "no_such_dir" / "out").string();
  try {
    export_all(map, make_slice(map.tree(), 0.0, 0.5), test_options(), bad, nlohmann::json{});
    FAIL() << "no ExportError";
  } catch (const ExportError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_dir"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(dir_));
}

TEST_F(Exports, DirectoryThatIsAFileThrows) {
  std::ofstream(dir_ / "plain") << "x";
  EXPECT_THROW(export_bt(make_map().tree(), dir_ / "plain" / "out.bt"), ExportError);
  EXPECT_FALSE(has_temp_files(dir_));
}

// An unwritable folder, made so that root (CI) cannot write it either: its path runs through a
// plain file. No output and no temporary file is left anywhere.
TEST_F(Exports, UnwritableFolderThrowsAndLeavesNoTempFile) {
  const fs::path file = dir_ / "not_a_folder";
  std::ofstream(file) << "x";
  const fs::path ro = file / "maps";
  try {
    const RadarMap map = make_map();
    export_all(map, make_slice(map.tree(), 0.0, 0.5), test_options(), (ro / "out").string(), nlohmann::json{});
    FAIL() << "no ExportError";
  } catch (const ExportError& e) {
    EXPECT_NE(std::string(e.what()).find(ro.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(has_temp_files(dir_));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);  // the file alone
}

TEST_F(Exports, UnknownGreyReadAsFreeIsRejectedBeforeWriting) {
  MapOptions options = test_options();
  options.slice_free_thresh = 0.25;  // would turn every unknown pixel into free space in nav2
  const RadarMap map = make_map();
  try {
    export_all(map, make_slice(map.tree(), 0.0, 0.5), options, prefix(), nlohmann::json{});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("map.slice_free_thresh"), std::string::npos);
  }
  EXPECT_TRUE(fs::is_empty(dir_));
  options.slice_free_thresh = 0.1;
  options.slice_occupied_thresh = 0.15;  // would read unknown as occupied
  EXPECT_THROW(check_slice_thresholds(options), std::invalid_argument);
}

TEST_F(Exports, FailingWriterKeepsTheOldFileAndRemovesTheTemp) {
  const fs::path target = dir_ / "report.json";
  write_file_atomically(target, std::string("old\n"));
  try {
    write_file_atomically(target, [](const fs::path& tmp) {
      std::ofstream(tmp) << "half";
      throw std::runtime_error("disk on fire");
    });
    FAIL() << "no ExportError";
  } catch (const ExportError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(target.string()), std::string::npos) << what;
    EXPECT_NE(what.find("disk on fire"), std::string::npos) << what;
  }
  EXPECT_EQ(read_all(target), "old\n");
  EXPECT_FALSE(has_temp_files(dir_));
  write_file_atomically(target, std::string("new\n"));
  EXPECT_EQ(read_all(target), "new\n");
}

const std::vector<std::string> kSaveSuffixes = {".bt",        ".ot",         ".pcd",        "_views.bin",
                                                "_slice.pgm", "_slice.yaml", "_report.json"};

TEST_F(Exports, SaveReportListsTheOtherFilesWithSizesAndCrc) {
  const RadarMap map = make_map();
  const SaveManifest m =
      export_all(map, make_slice(map.tree(), 0.0, 0.5), test_options(), prefix(), {{"source", "test"}}, 42ul);
  const nlohmann::json save = nlohmann::json::parse(read_all(prefix() + "_report.json"))["save"];
  EXPECT_EQ(save, m.to_json());
  EXPECT_EQ(save["id"], m.id);
  EXPECT_FALSE(m.id.empty());
  EXPECT_EQ(save["map_version"], 42);
  ASSERT_EQ(save["files"].size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    const nlohmann::json& f = save["files"][i];
    EXPECT_EQ(f["name"], "out" + kSaveSuffixes[i]);
    const std::string bytes = read_all(dir_ / f["name"].get<std::string>());
    EXPECT_GT(bytes.size(), 0u);
    EXPECT_EQ(f["bytes"].get<std::uintmax_t>(), bytes.size()) << f["name"];
    const auto crc = ::crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(bytes.size()));
    EXPECT_EQ(f["crc32"].get<unsigned long>(), crc) << f["name"];
  }
  // Offline runs have no map version; every save gets its own id.
  const SaveManifest offline = export_all(map, make_slice(map.tree(), 0.0, 0.5), test_options(), prefix(), nullptr);
  EXPECT_TRUE(nlohmann::json::parse(read_all(prefix() + "_report.json"))["save"]["map_version"].is_null());
  EXPECT_NE(offline.id, m.id);
}

TEST_F(Exports, FailedFourthFileLeavesThePreviousSetByteIdentical) {
  RadarMap map = make_map();
  export_all(map, make_slice(map.tree(), 0.0, 0.5), test_options(), prefix(), {{"run", 1}});
  std::map<std::string, std::string> before;
  for (const std::string& suffix : kSaveSuffixes) before[suffix] = read_all(prefix() + suffix);
  // The 4th file's target becomes a non-empty directory: nothing can replace it, not even as root.
  fs::remove(prefix() + "_slice.pgm");
  fs::create_directories(prefix() + "_slice.pgm/keep");
  before.erase("_slice.pgm");
  map.add_evidence({-1.0, -1.0, 0.2}, 3.0, 1.0f);  // the new save would differ in every file
  try {
    export_all(map, make_slice(map.tree(), 0.0, 0.5), test_options(), prefix(), {{"run", 2}});
    FAIL() << "no ExportError";
  } catch (const ExportError& e) {
    EXPECT_NE(std::string(e.what()).find("out_slice.pgm"), std::string::npos) << e.what();
  }
  for (const auto& [suffix, bytes] : before) EXPECT_EQ(read_all(prefix() + suffix), bytes) << suffix;
  EXPECT_TRUE(fs::is_directory(prefix() + "_slice.pgm/keep"));
  EXPECT_FALSE(has_temp_files(dir_));
}

// Six files a..f in dir_; `old` holds the ones that exist beforehand with their content.
class FileSet : public Exports {
 protected:
  fs::path file(int i) const { return dir_ / std::string(1, static_cast<char>('a' + i)); }
  void write_old(std::initializer_list<int> which) {
    for (int i : which) {
      old_[i] = "old " + std::to_string(i) + "\n";
      std::ofstream(file(i), std::ios::binary) << old_[i];
    }
  }
  // Every old file still has its bytes; the others do not exist (except `except`).
  void expect_untouched(int except = -1) {
    for (int i = 0; i < 6; ++i) {
      if (i == except) continue;
      if (old_.count(i))
        EXPECT_EQ(read_all(file(i)), old_[i]) << file(i);
      else
        EXPECT_FALSE(fs::exists(file(i))) << file(i);
    }
    EXPECT_FALSE(has_temp_files(dir_));
  }
  std::map<int, std::string> old_;
};

TEST_F(FileSet, CommitReplacesEveryFile) {
  write_old({0, 2});
  AtomicFileSet set;
  for (int i = 0; i < 6; ++i) EXPECT_EQ(set.write(file(i), std::string(static_cast<std::size_t>(i + 1), 'n')), i + 1u);
  EXPECT_EQ(read_all(file(0)), old_[0]);  // nothing replaced before commit()
  EXPECT_FALSE(fs::exists(file(1)));
  set.commit();
  for (int i = 0; i < 6; ++i) EXPECT_EQ(read_all(file(i)), std::string(static_cast<std::size_t>(i + 1), 'n'));
  EXPECT_FALSE(has_temp_files(dir_));
}

TEST_F(FileSet, FailingFourthWriterReplacesNothing) {
  write_old({0, 1, 2, 3, 4, 5});
  try {
    AtomicFileSet set;
    for (int i = 0; i < 6; ++i) {
      if (i == 3) {
        set.write(file(i), [](const fs::path& tmp) {
          std::ofstream(tmp) << "half";
          throw std::runtime_error("disk full");
        });
      } else {
        set.write(file(i), std::string("new\n"));
      }
    }
    set.commit();
    FAIL() << "no ExportError";
  } catch (const ExportError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file(3).string()), std::string::npos) << what;
    EXPECT_NE(what.find("disk full"), std::string::npos) << what;
  }
  expect_untouched();
}

TEST_F(FileSet, UncommittedSetLeavesNoTemporaryFile) {
  write_old({0});
  {
    AtomicFileSet set;
    set.write(file(0), std::string("new\n"));
    set.write(file(1), std::string("new\n"));
  }
  expect_untouched();
}

TEST_F(FileSet, FailedRenameRestoresTheFilesRenamedBeforeIt) {
  write_old({0, 2, 4, 5});  // b (1) and d (3) are new
  AtomicFileSet set;
  for (int i = 0; i < 5; ++i) set.write(file(i), std::string("new\n"));
  // After d was written, its target turns into a non-empty directory: the rename of d fails
  // after a, b and c are in place, and they must be undone.
  set.write(file(5), [&](const fs::path& tmp) {
    fs::create_directories(file(3) / "keep");
    std::ofstream(tmp) << "new\n";
  });
  try {
    set.commit();
    FAIL() << "no ExportError";
  } catch (const ExportError& e) {
    EXPECT_NE(std::string(e.what()).find("'" + file(3).string() + "'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no file of the set was replaced"), std::string::npos) << e.what();
  }
  expect_untouched(3);
  EXPECT_TRUE(fs::is_directory(file(3) / "keep"));
}

TEST_F(FileSet, DirectoryTargetAndRepeatedPathAreRefused) {
  fs::create_directories(file(2));
  AtomicFileSet set;
  set.write(file(0), std::string("x"));
  EXPECT_THROW(set.write(file(0), std::string("y")), ExportError);
  EXPECT_FALSE(has_temp_files(dir_));  // a failed write drops the whole set
  EXPECT_THROW(set.write(file(2), std::string("x")), ExportError);
  EXPECT_THROW(set.write(dir_ / "missing" / "x", std::string("x")), ExportError);
  EXPECT_FALSE(has_temp_files(dir_));
  EXPECT_FALSE(fs::exists(file(0)));
}

TEST(RadarMapTest, EvidenceMissesAndIntensityMean) {
  RadarMap map(test_options());
  const Vec3 p{0.51, -0.27, 0.12};
  map.add_evidence(p, 1.0, 2.0f);
  map.add_evidence(p, 3.0, 6.0f);
  const octomap::OcTreeKey key = map.tree().coordToKey(p.x(), p.y(), p.z());
  EXPECT_DOUBLE_EQ(map.intensity_at(key), (1.0 * 2.0 + 3.0 * 6.0) / 4.0);
  const float hit = map.tree().getProbHitLog();
  EXPECT_FLOAT_EQ(map.tree().search(key)->getLogOdds(), std::min(4.0f * hit, map.tree().getClampingThresMaxLog()));
  map.add_miss(p, 0.5);
  EXPECT_FLOAT_EQ(map.tree().search(key)->getLogOdds(),
                  std::min(4.0f * hit, map.tree().getClampingThresMaxLog()) + 0.5f * map.tree().getProbMissLog());
  EXPECT_EQ(map.intensity_at(map.tree().coordToKey(5.0, 5.0, 5.0)), 0.0);

  map.add_evidence(p, 0.0, 1.0f);
  map.add_evidence(p, std::nan(""), 1.0f);
  map.add_evidence({1e9, 0.0, 0.0}, 1.0, 1.0f);
  map.add_evidence(p, 1.0, std::nanf(""));
  EXPECT_EQ(map.n_updates(), 3u);
  EXPECT_EQ(map.n_rejected(), 4u);

  map.clear();
  EXPECT_EQ(map.tree().size(), 0u);
  EXPECT_EQ(map.n_updates(), 0u);
  EXPECT_EQ(map.intensity_at(key), 0.0);
}

TEST(RadarMapTest, AppliesTheSensorModel) {
  MapOptions o = test_options();
  o.prob_hit = 0.8;
  o.clamp_max = 0.9;
  o.occupancy_thresh = 0.6;
  const RadarMap map(o);
  EXPECT_DOUBLE_EQ(map.tree().getResolution(), 0.05);
  EXPECT_NEAR(map.tree().getProbHit(), 0.8, 1e-6);
  EXPECT_NEAR(map.tree().getClampingThresMax(), 0.9, 1e-6);
  EXPECT_NEAR(map.tree().getOccupancyThres(), 0.6, 1e-6);
  o.prob_hit = 0.4;
  EXPECT_THROW({ const RadarMap bad(o); }, std::invalid_argument);
}

}  // namespace
}  // namespace omni
