// `octo_server` offline writes PREFIX.html beside the save set: the viewer with the run's map,
// path and truth embedded (the same voxels as PREFIX.pcd, the same slice as PREFIX_slice.pgm),
// and with --figures the figure PNGs. The browser side is test_e2e_browser.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "support/process_helper.hpp"

namespace omni {
namespace {

namespace fs = std::filesystem;
const std::string kRoot = OMNI_SOURCE_DIR;
const std::string kBin = std::string(OMNI_BINARY_DIR) + "/octo_server/apps/";

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The JSON the page embeds (window.OMNI_EMBEDDED).
nlohmann::json embedded(const std::string& page) {
  const std::string key = "window.OMNI_EMBEDDED = ";
  const std::size_t at = page.find(key);
  if (at == std::string::npos) return nullptr;
  const std::size_t end = page.find(";</script>", at);
  return nlohmann::json::parse(page.substr(at + key.size(), end - at - key.size()), nullptr, false);
}

TEST(ViewerCli, OfflineRunWritesASelfContainedHtml) {
  const fs::path dir = fs::temp_directory_path() / ("omni_viewer_cli_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string prefix = (dir / "run").string();
  test::ChildProcess p({kBin + "octo_server", "--config", kRoot + "/config/default.yaml", "--out", prefix},
                       (dir / "run.log").string());
  ASSERT_EQ(p.wait(300), 0) << p.log();
  EXPECT_NE(p.log().find("wrote " + prefix + ".html"), std::string::npos) << p.log();
  const std::string page = read_text(prefix + ".html");
  const nlohmann::json d = embedded(page);
  ASSERT_TRUE(d.is_object()) << page.substr(0, 200);
  EXPECT_EQ(d["title"], "run");
  // The voxels are the PCD's points (20 bytes each there, 16 here).
  const std::string pcd = read_text(prefix + ".pcd");
  const std::size_t points = std::stoul(pcd.substr(pcd.find("\nPOINTS ") + 8));
  EXPECT_GT(points, 50u);
  EXPECT_EQ(d["voxels"]["count"], points);
  // The slice has the PGM's size.
  const std::string pgm = read_text(prefix + "_slice.pgm");
  std::istringstream header(pgm.substr(3));
  int w = 0, h = 0;
  header >> w >> h;
  EXPECT_EQ(d["slice"]["width"], w);
  EXPECT_EQ(d["slice"]["height"], h);
  // The path: the scene drives 4 m along +x; the truth: its six objects.
  ASSERT_GT(d["path"]["count"].get<int>(), 20);
  EXPECT_NEAR(d["path"]["poses"].back()[1].get<double>(), 4.0, 0.05);
  ASSERT_EQ(d["truth"].size(), 6u);
  EXPECT_EQ(d["truth"][0]["name"], "can_1");
  EXPECT_TRUE(d["summary"].contains("quality"));
  EXPECT_TRUE(d["figures"].empty());
  // Not in the save set: the report's manifest does not list it.
  const nlohmann::json report = nlohmann::json::parse(read_text(prefix + "_report.json"));
  for (const auto& f : report["save"]["files"]) EXPECT_NE(f["name"], "run.html");
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace omni
