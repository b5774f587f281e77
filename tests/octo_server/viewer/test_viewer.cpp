// The viewer's data and page: the slice PNG has the PGM's pixels, the voxel array the occupied
// voxel centres, the path is thinned and bounded, the page inlines everything and nothing in the
// embedded data can end its script early, and PREFIX.html's data holds the map, path and truth.
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "octo_server/export/atomic_file.hpp"
#include "octo_server/export/exports.hpp"
#include "octo_server/viewer/map_views.hpp"
#include "octo_server/viewer/page.hpp"
#include "octo_server/viewer/pose_path.hpp"
#include "octo_server/viewer/standalone.hpp"

namespace omni {
namespace {

namespace fs = std::filesystem;

struct Grey {
  int width = 0, height = 0;
  std::vector<unsigned char> pixels;
};

Grey decode_png(const std::string& bytes) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) throw std::runtime_error(png.message);
  png.format = PNG_FORMAT_GRAY;
  Grey g{static_cast<int>(png.width), static_cast<int>(png.height), {}};
  g.pixels.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, g.pixels.data(), 0, nullptr)) throw std::runtime_error(png.message);
  return g;
}

std::string decode_base64(const std::string& text) {
  static const std::string kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned v = 0;
  int bits = 0;
  for (char c : text) {
    if (c == '=') break;
    v = v << 6 | static_cast<unsigned>(kAlphabet.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<char>((v >> bits) & 0xff));
    }
  }
  return out;
}

std::vector<float> floats_of(const std::string& bytes) {
  std::vector<float> f(bytes.size() / sizeof(float));
  std::memcpy(f.data(), bytes.data(), f.size() * sizeof(float));
  return f;
}

TEST(SlicePng, HasThePgmPixelsTopRowHighestY) {
  SliceGrid g;
  g.resolution_m = 0.1;
  g.width = 3;
  g.height = 2;
  g.cells = {SliceGrid::kOccupied, SliceGrid::kFree, SliceGrid::kUnknown,    // row y = 0
             SliceGrid::kFree,     SliceGrid::kFree, SliceGrid::kOccupied};  // row y = 1
  const Grey png = decode_png(slice_png_bytes(g));
  ASSERT_EQ(png.width, 3);
  ASSERT_EQ(png.height, 2);
  EXPECT_EQ(png.pixels, (std::vector<unsigned char>{kPgmFree, kPgmFree, kPgmOccupied,  //
                                                    kPgmOccupied, kPgmFree, kPgmUnknown}));
  // The same pixels as the PGM after its header.
  const std::string pgm = slice_pgm_bytes(g);
  EXPECT_EQ(pgm.substr(pgm.size() - 6), std::string(png.pixels.begin(), png.pixels.end()));
  const Grey empty = decode_png(slice_png_bytes(SliceGrid{0.1, 0.0, 0.0, 0, 0, {}}));
  EXPECT_EQ(empty.width, 1);
  EXPECT_EQ(empty.pixels, std::vector<unsigned char>{kPgmUnknown});
}

TEST(VoxelBytes, AreTheOccupiedVoxelCentresWithIntensity) {
  MapOptions o;
  RadarMap map(o);
  map.add_evidence(Vec3(1.01, 2.01, 0.11), 1.0, 3.0f);
  map.add_evidence(Vec3(-0.51, 0.33, 0.05), 1.0, 5.0f);
  const std::vector<float> v = floats_of(voxel_bytes(map));
  ASSERT_EQ(v.size(), 2 * kVoxelFloats);
  const octomap::OcTree& t = map.tree();
  int matched = 0;
  for (std::size_t i = 0; i < 2; ++i) {
    const float* p = &v[i * kVoxelFloats];
    const octomap::OcTreeKey k = t.coordToKey(p[0], p[1], p[2]);
    EXPECT_FLOAT_EQ(p[0], static_cast<float>(t.keyToCoord(k[0])));  // a voxel centre
    EXPECT_TRUE(t.isNodeOccupied(t.search(k)));
    EXPECT_FLOAT_EQ(p[3], static_cast<float>(map.intensity_at(k)));
    matched += (std::abs(p[0] - 1.01) < o.resolution_m && std::abs(p[3] - 3.0f) < 1e-6f) ? 1 : 0;
  }
  EXPECT_EQ(matched, 1);
  EXPECT_TRUE(voxel_bytes(RadarMap(o)).empty());
}

TEST(VoxelBytes, ExpandPrunedLeaves) {
  MapOptions o;
  RadarMap map(o);
  const double r = map.tree().getResolution();
  // The eight children of one parent, hit until clamped alike: the tree prunes them into one leaf.
  for (int n = 0; n < 30; ++n)
    for (int i = 0; i < 8; ++i)
      map.add_evidence(Vec3((0.5 + (i & 1)) * r, (0.5 + (i >> 1 & 1)) * r, (0.5 + (i >> 2)) * r), 1.0, 1.0f);
  std::size_t leaves = 0;
  for (auto it = map.tree().begin_leafs(); it != map.tree().end_leafs(); ++it) ++leaves;
  ASSERT_EQ(leaves, 1u);
  EXPECT_EQ(floats_of(voxel_bytes(map)).size(), 8 * kVoxelFloats);
}

Iso3 pose(double x, double y, double yaw) {
  Iso3 T = Iso3::Identity();
  T.translate(Vec3(x, y, 0.0));
  T.rotate(Eigen::AngleAxisd(yaw, Vec3::UnitZ()));
  return T;
}

TEST(PosePath, KeepsStepsTurnsAndTheLatestPose) {
  PosePath path(0.02, 0.035, 1000);
  for (int i = 0; i <= 1000; ++i) path.add(i * 0.01, pose(i * 0.001, 0.0, 0.0));  // 1 m in 1 mm steps
  const auto& p = path.poses();
  EXPECT_GE(p.size(), 50u);
  EXPECT_LE(p.size(), 52u);
  EXPECT_DOUBLE_EQ(p.back().x_m, 1.0);  // the latest frame
  EXPECT_DOUBLE_EQ(p.back().stamp_s, 10.0);
  path.add(10.01, pose(1.0, 0.0, 0.1));  // a turn on the spot is kept
  EXPECT_NEAR(path.poses().back().yaw_rad, 0.1, 1e-12);
  const nlohmann::json j = path.to_json();
  EXPECT_EQ(j["count"], path.poses().size());
  EXPECT_EQ(j["fields"][4], "yaw_rad");
  EXPECT_DOUBLE_EQ(j["poses"].back()[4].get<double>(), path.poses().back().yaw_rad);
}

TEST(PosePath, StaysBoundedOnALongRun) {
  PosePath path(0.02, 0.035, 64);
  for (int i = 0; i < 100000; ++i) path.add(i * 0.1, pose(i * 0.05, 0.0, 0.0));
  EXPECT_LE(path.poses().size(), 64u);
  EXPECT_GE(path.poses().size(), 16u);
  EXPECT_DOUBLE_EQ(path.poses().front().x_m, 0.0);
  EXPECT_DOUBLE_EQ(path.poses().back().x_m, 99999 * 0.05);
  for (std::size_t i = 1; i < path.poses().size(); ++i) EXPECT_GT(path.poses()[i].stamp_s, path.poses()[i - 1].stamp_s);
}

TEST(PosePath, ClearForgetsThePosesAndTheThinnedSteps) {
  PosePath path(0.02, 0.035, 64);
  for (int i = 0; i < 1000; ++i) path.add(i * 0.1, pose(i * 0.05, 0.0, 0.0));  // thinned: steps doubled
  path.clear();
  EXPECT_TRUE(path.poses().empty());
  EXPECT_EQ(path.to_json()["count"], 0);
  // As new: 3 cm steps are kept again, each one.
  for (int i = 0; i < 10; ++i) path.add(i * 0.1, pose(i * 0.03, 0.0, 0.0));
  EXPECT_EQ(path.poses().size(), 10u);
}

TEST(Base64, MatchesRfc4648) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(base64(std::string("\xff\x00\x80", 3)), "/wCA");
}

// The JSON after "window.OMNI_EMBEDDED = " up to the ";" that ends it.
nlohmann::json embedded_of(const std::string& page) {
  const std::string key = "window.OMNI_EMBEDDED = ";
  const std::size_t at = page.find(key);
  if (at == std::string::npos) return "missing";
  const std::size_t end = page.find(";</script>", at);
  return nlohmann::json::parse(page.substr(at + key.size(), end - at - key.size()));
}

TEST(ViewerPage, InlinesScriptAndStyleAndNothingElse) {
  const std::string page = viewer_page(nullptr);
  EXPECT_EQ(page.rfind("<!doctype html>", 0), 0u);
  EXPECT_EQ(page.find("/*OMNI_"), std::string::npos);
  EXPECT_NE(page.find("<canvas id=\"slice\""), std::string::npos);
  EXPECT_NE(page.find("#status"), std::string::npos);  // the CSS
  EXPECT_GT(page.size(), viewer_asset("viewer.js").size());
  EXPECT_TRUE(embedded_of(page).is_null());
  // Nothing is loaded from elsewhere: no external script, style sheet or image.
  for (const char* ref : {"src=\"http", "href=\"http", "src=\"//", "href=\"//", "stylesheet"})
    EXPECT_EQ(page.find(ref), std::string::npos) << ref;
  // Exactly the page's own two scripts close.
  std::size_t closes = 0;
  for (std::size_t at = page.find("</script"); at != std::string::npos; at = page.find("</script", at + 1)) ++closes;
  EXPECT_EQ(closes, 2u);
}

TEST(ViewerPage, EmbeddedDataCannotCloseTheScript) {
  const nlohmann::json data = {{"title", "</script><script>alert(1)</script>"}};
  const std::string page = viewer_page(data);
  EXPECT_EQ(page.find("<script>alert"), std::string::npos);
  EXPECT_EQ(embedded_of(page), data);
}

class Standalone : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("omni_viewer_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Standalone, EmbedsMapSlicePathTruthAndFigures) {
  MapOptions o;
  RadarMap map(o);
  map.add_evidence(Vec3(1.01, 2.01, 0.11), 1.0, 3.0f);
  const SliceGrid slice = make_slice(map.tree(), o.slice_z_min_m, o.slice_z_max_m);
  PosePath path;
  path.add(0.0, pose(0, 0, 0));
  path.add(1.0, pose(0.5, 0, 0));
  GroundTruth truth;
  truth.objects.push_back({"can", ObjectKind::Cylinder, "metal", Vec2(0.7, 0.55), 0.033, {}, {}, 0.0, 0.6});
  truth.objects.push_back({"wall", ObjectKind::Wall, "drywall", {}, 0.0, Vec2(-0.5, 2.2), Vec2(4.5, 2.2), 0.0, 2.5});
  write_file_atomically(dir_ / "run_map.png", slice_png_bytes(slice));
  StandaloneView view{
      "run", &map, &slice, &path, &truth, {{"source", "sim:x"}}, {dir_ / "run_map.png", dir_ / "none.png"}};

  const fs::path html = dir_ / "run.html";
  write_standalone_html(view, html);
  std::ifstream in(html);
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const nlohmann::json d = embedded_of(page);
  EXPECT_EQ(d, standalone_data(view));
  EXPECT_EQ(d["title"], "run");
  const Grey png = decode_png(decode_base64(d["slice"]["png_base64"]));
  EXPECT_EQ(png.width, slice.width);
  EXPECT_EQ(png.height, slice.height);
  EXPECT_DOUBLE_EQ(d["slice"]["origin_x_m"].get<double>(), slice.origin_x_m);
  EXPECT_EQ(decode_base64(d["voxels"]["base64"]), voxel_bytes(map));
  EXPECT_EQ(d["voxels"]["count"], 1);
  EXPECT_EQ(d["path"]["count"], 2);
  ASSERT_EQ(d["truth"].size(), 2u);
  EXPECT_EQ(d["truth"][0]["kind"], "cylinder");
  EXPECT_DOUBLE_EQ(d["truth"][0]["radius_m"].get<double>(), 0.033);
  EXPECT_EQ(d["truth"][1]["b_xy"][0], 4.5);
  ASSERT_EQ(d["figures"].size(), 1u);  // the missing one is skipped
  EXPECT_EQ(d["figures"][0]["name"], "run_map.png");
  EXPECT_EQ(decode_base64(d["figures"][0]["png_base64"]), slice_png_bytes(slice));
  EXPECT_EQ(d["summary"]["source"], "sim:x");
  for (const auto& e : fs::directory_iterator(dir_))  // written via a temporary file, none left
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();

  view.truth = nullptr;
  view.path = nullptr;
  const nlohmann::json bare = standalone_data(view);
  EXPECT_TRUE(bare["truth"].is_null());
  EXPECT_EQ(bare["path"]["count"], 0);
  view.map = nullptr;
  EXPECT_THROW(standalone_data(view), std::invalid_argument);
  EXPECT_THROW(write_standalone_html(StandaloneView{"x", &map, &slice}, dir_ / "missing" / "x.html"), ExportError);
}

}  // namespace
}  // namespace omni
