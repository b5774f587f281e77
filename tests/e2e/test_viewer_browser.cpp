// The viewer in real browsers (label "browser"; one CTest test per browser, so the two run in
// parallel): Debian's chromium (headless, DevTools protocol) and firefox-esr (WebDriver BiDi, on
// its own Xvfb display so that WebGL runs), driven by tests/browser/viewer_check.mjs
// (puppeteer-core from octo_server/viewer/node_modules), load the page of `octo_server --http` fed
// by radar_emulator at 4x. Checked here: the page received map versions over /events; the slice
// screenshot shows occupied (black) pixels where the scene's cans are, at the metre->pixel
// positions of the view contract (octo_server/viewer/web/slice_view.js); the 3D view drew voxels
// with WebGL, coloured by height and, after the toggle, differently by echo intensity; the save
// button made a complete save set and its PREFIX.html; an offline run's PREFIX.html and the saved
// one, opened as files with the network off, draw the same. Any JavaScript error in the console
// fails. Node, the browser (and Xvfb) run in their own process group, killed at the end.
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "octo_server/config/loader.hpp"
#include "octo_server/run/source_factory.hpp"
#include "radar_io/link/socket.hpp"
#include "support/process_helper.hpp"

// Last: httplib.h pulls in <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace omni {
namespace {

namespace fs = std::filesystem;
const std::string kRoot = OMNI_SOURCE_DIR;
const std::string kBin = std::string(OMNI_BINARY_DIR) + "/octo_server/apps/";
const std::string kConfig = kRoot + "/config/default.yaml";

struct Rgb {
  int width = 0, height = 0;
  std::vector<unsigned char> px;  // r g b per pixel, row 0 on top
  const unsigned char* at(int x, int y) const { return &px[3 * (static_cast<std::size_t>(y) * width + x)]; }
};

Rgb read_png(const fs::path& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  Rgb img;
  if (!png_image_begin_read_from_file(&png, path.c_str())) return img;
  png.format = PNG_FORMAT_RGB;
  img.px.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, img.px.data(), 0, nullptr)) return {};
  img.width = static_cast<int>(png.width);
  img.height = static_cast<int>(png.height);
  return img;
}

// The view the test asks the page for, and where it draws a world point (slice_view.js).
struct View {
  double cx = 0, cy = 0, s = 0;
  std::pair<double, double> pixel(const Vec2& p, int w, int h) const {
    return {w / 2.0 + (p.x() - cx) * s, h / 2.0 - (p.y() - cy) * s};
  }
};

// Black pixels (occupied, as map_server draws it) within radius_px of (x, y).
int dark_pixels_near(const Rgb& img, std::pair<double, double> at, double radius_px) {
  int n = 0;
  for (int y = std::max(0, static_cast<int>(at.second - radius_px));
       y <= std::min(img.height - 1, static_cast<int>(at.second + radius_px)); ++y)
    for (int x = std::max(0, static_cast<int>(at.first - radius_px));
         x <= std::min(img.width - 1, static_cast<int>(at.first + radius_px)); ++x) {
      const unsigned char* p = img.at(x, y);
      if (std::hypot(x - at.first, y - at.second) <= radius_px && p[0] < 60 && p[1] < 60 && p[2] < 60) ++n;
    }
  return n;
}

// Pixels of the 3D view coloured like voxels: saturated (by height or intensity), where the background,
// the grid and the path are grey or white (voxel_view.js).
int voxel_pixels(const Rgb& img) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const unsigned char* p = img.at(x, y);
      const int hi = std::max({p[0], p[1], p[2]}), lo = std::min({p[0], p[1], p[2]});
      if (hi - lo > 80) ++n;
    }
  return n;
}

// Pixels whose colour differs clearly between two images of the same size.
int pixels_differing(const Rgb& a, const Rgb& b) {
  int n = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      const unsigned char *p = a.at(x, y), *q = b.at(x, y);
      if (std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 90) ++n;
    }
  return n;
}

// Kills a whole process group (node and the chromium it started) when it goes out of scope.
struct GroupKiller {
  pid_t group;
  ~GroupKiller() {
    if (group > 0) ::kill(-group, SIGKILL);
  }
};

struct Browser {
  const char* name;        // viewer_check.mjs's "browser"
  const char* executable;  // Debian's package
};

void PrintTo(const Browser& b, std::ostream* os) {
  *os << b.name;
}

class ViewerBrowser : public ::testing::TestWithParam<Browser> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("omni_viewer_browser_" + std::string(GetParam().name) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "profile");
  }
  // The screenshots stay for a look when the test failed or OMNI_KEEP_SCREENSHOTS is set.
  void TearDown() override {
    if (!HasFailure() && !std::getenv("OMNI_KEEP_SCREENSHOTS")) fs::remove_all(dir_);
  }
  std::string log(const char* name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

TEST_P(ViewerBrowser, LivePageAndOfflineHtmlShowTheMap) {
  const Browser browser = GetParam();
  ASSERT_TRUE(fs::exists(browser.executable)) << browser.executable << " is missing (scripts/setup installs it)";
  // The scene's cans and a view that holds them all.
  const AppConfig config = load_config(kConfig, {});
  const auto scene = open_source(config.source_uri, config);
  ASSERT_TRUE(scene->truth());
  std::vector<TruthObject> cans;
  for (const TruthObject& o : scene->truth()->objects)
    if (o.kind == ObjectKind::Cylinder && o.material == "metal") cans.push_back(o);
  ASSERT_GE(cans.size(), 3u);
  View view{1.9, 1.1, 80.0};

  // An offline run of the same scene writes its PREFIX.html.
  const std::string offline = (dir_ / "offline").string();
  test::ChildProcess run({kBin + "octo_server", "--config", kConfig, "--out", offline}, log("offline.log"));
  ASSERT_EQ(run.wait(300), 0) << run.log();
  ASSERT_TRUE(fs::exists(offline + ".html")) << run.log();

  // The server first, on a radar port nobody listens on yet (its tcp: source retries): the
  // emulator starts streaming only once the page is open, so the page sees the map grow.
  std::uint16_t radar_port = 0;
  {
    net::Socket probe = net::listen_tcp(net::parse_endpoint("127.0.0.1:0"));
    radar_port = net::local_port(probe);
  }
  const std::string radar = "127.0.0.1:" + std::to_string(radar_port);
  test::ChildProcess server({kBin + "octo_server", "--config", kConfig, "--source", "tcp:" + radar, "--http",
                             "127.0.0.1:0", "--out", (dir_ / "live").string()},
                            log("server.log"));
  const auto http_port = server.wait_for_log(R"(listening on http://127\.0\.0\.1:(\d+))", 60);
  ASSERT_TRUE(http_port) << server.log();
  httplib::Client client("127.0.0.1", std::stoi(*http_port));
  auto page = client.Get("/");
  ASSERT_TRUE(page && page->status == 200);
  RecordProperty("page_kb", std::to_string(page->body.size() / 1024));
  std::cout << "viewer page: " << page->body.size() / 1024 << " KB\n";

  const nlohmann::json job = {{"node_modules", kRoot + "/octo_server/viewer/node_modules"},
                              {"browser", browser.name},
                              {"executable", browser.executable},
                              {"user_data_dir", (dir_ / "profile").string()},
                              {"out_dir", dir_.string()},
                              {"view", {{"cx", view.cx}, {"cy", view.cy}, {"s", view.s}}},
                              {"live_url", "http://127.0.0.1:" + *http_port + "/"},
                              {"save_prefix", "browser_save"},
                              {"html_file", offline + ".html"}};
  std::ofstream(dir_ / "job.json") << job.dump(2);
  test::ChildProcess node(
      {"/usr/bin/setsid", NODE_EXECUTABLE, kRoot + "/tests/browser/viewer_check.mjs", (dir_ / "job.json").string()},
      log("node.log"));
  GroupKiller killer{node.pid()};
  ASSERT_TRUE(node.wait_for_log("(page ready)", 180)) << node.log();
  test::ChildProcess emulator({kBin + "radar_emulator", "--config", kConfig, "--listen", radar, "--speed", "4"},
                              log("emulator.log"));
  const int node_rc = node.wait(600);
  std::ifstream result_file(dir_ / "result.json");
  ASSERT_TRUE(result_file) << node.log();
  const nlohmann::json r = nlohmann::json::parse(result_file);
  ASSERT_EQ(node_rc, 0) << r.dump(2) << node.log();
  EXPECT_EQ(r["console_errors"], nlohmann::json::array()) << r["console_errors"].dump(2);

  // Live: map versions came over /events, the views show the last one.
  const nlohmann::json& live = r["live"];
  const auto& versions = live["versions_seen"];
  ASSERT_GE(versions.size(), 3u) << live.dump(2);
  EXPECT_TRUE(std::is_sorted(versions.begin(), versions.end()));
  EXPECT_EQ(live["shown_version"], live["final_status"]["map"]["version"]);
  EXPECT_GE(live["status_events"].get<int>(), 2);
  EXPECT_GT(live["voxels_drawn"].get<int>(), 50);
  EXPECT_EQ(live["final_status"]["frames"]["dropped"], 0);
  std::vector<double> latencies = live["latencies_ms"].get<std::vector<double>>();
  if (!latencies.empty()) {
    std::nth_element(latencies.begin(), latencies.begin() + latencies.size() / 2, latencies.end());
    RecordProperty("map_to_page_p50_ms", std::to_string(latencies[latencies.size() / 2]));
    std::cout << "map change -> page shows it: p50 " << latencies[latencies.size() / 2] << " ms over "
              << latencies.size() << " map events\n";
  }

  // The save button: a complete save set under the map folder, the report listing the others.
  const nlohmann::json& save = live["save"];
  EXPECT_EQ(save["prefix"], (dir_ / "browser_save").string());
  const nlohmann::json report = nlohmann::json::parse(std::ifstream(dir_ / "browser_save_report.json"));
  EXPECT_EQ(report["save"]["id"], save["save_id"]);
  ASSERT_GE(report["save"]["files"].size(), 6u);
  for (const auto& f : report["save"]["files"]) {
    const fs::path p = dir_ / f["name"].get<std::string>();
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_EQ(fs::file_size(p), f["bytes"].get<std::uintmax_t>()) << p;
  }

  // The screenshots: black pixels at every can, none where nothing is; voxels drawn in 3D.
  for (const char* prefix : {"live", "offline", "saved"}) {
    SCOPED_TRACE(prefix);
    const Rgb slice = read_png(dir_ / (std::string(prefix) + "_slice.png"));
    ASSERT_GT(slice.width, 100);
    for (const TruthObject& can : cans) {
      const auto at = view.pixel(can.center_xy, slice.width, slice.height);
      EXPECT_GT(dark_pixels_near(slice, at, (can.radius_m + 0.12) * view.s), 3)
          << can.name << " at pixel " << at.first << ", " << at.second;
    }
    EXPECT_EQ(dark_pixels_near(slice, view.pixel(Vec2(1.0, -1.0), slice.width, slice.height), 0.3 * view.s), 0);
    const Rgb voxels = read_png(dir_ / (std::string(prefix) + "_voxels.png"));
    ASSERT_GT(voxels.width, 100);
    EXPECT_GT(voxel_pixels(voxels), 200);
  }
  // Colour by echo intensity: the same voxels, other colours, spread over a real intensity range.
  {
    const nlohmann::json& modes = live["colour_modes"];
    const Rgb height = read_png(dir_ / "live_voxels.png"), intensity = read_png(dir_ / "live_voxels_intensity.png");
    ASSERT_EQ(intensity.width, height.width);
    ASSERT_EQ(intensity.height, height.height);
    EXPECT_GT(voxel_pixels(intensity), 200);
    EXPECT_GT(pixels_differing(height, intensity), 100) << modes.dump(2);
    EXPECT_LT(modes["intensity_range"][0].get<double>(), modes["intensity_range"][1].get<double>()) << modes.dump(2);
    EXPECT_NE(modes["intensity_note"].get<std::string>().find("echo intensity"), std::string::npos);
    EXPECT_EQ(modes["back_to"], "height");
  }
  for (const char* file : {"offline", "saved"}) {
    SCOPED_TRACE(file);
    EXPECT_EQ(r[file]["mode"], "standalone");
    EXPECT_EQ(r[file]["ready"], true);
    EXPECT_EQ(r[file]["refused_requests"], nlohmann::json::array());
  }
  // The save button's PREFIX.html: listed in the reply, complete, showing the map and path saved.
  const std::string saved_html = (dir_ / "browser_save.html").string();
  EXPECT_EQ(save["files"].back(), saved_html);
  std::ifstream html_in(saved_html);
  const std::string html((std::istreambuf_iterator<char>(html_in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(html.rfind("<!doctype html>", 0), 0u);
  EXPECT_NE(html.find("</html>", html.size() - 16), std::string::npos);
  EXPECT_EQ(r["saved"]["title"], "browser_save");
  EXPECT_EQ(r["saved"]["voxels_drawn"], live["voxels_drawn"]);
  EXPECT_GT(r["saved"]["path_poses"].get<int>(), 20);

  EXPECT_EQ(emulator.wait(60), 0) << emulator.log();
  server.signal(SIGTERM);
  EXPECT_EQ(server.wait(120), 0) << server.log();
}

INSTANTIATE_TEST_SUITE_P(Browsers, ViewerBrowser,
                         ::testing::Values(Browser{"chromium", "/usr/bin/chromium"},
                                           Browser{"firefox", "/usr/bin/firefox-esr"}),
                         [](const ::testing::TestParamInfo<Browser>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace omni
