// The viewer's routes of the live HTTP API in process: GET / serves the page, /slice.png has the
// PGM's pixels with the slice's place in headers, /voxels.bin the occupied voxels of the map
// version it names, /path.json the poses mapped, and /events streams map versions and status;
// the event hub never waits for a browser: a slow one is dropped and counted, a vanished one too.
// POST /save also writes PREFIX.html (the viewer with the map saved); POST /reset forgets the path.
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <thread>

#include "octo_server/config/loader.hpp"
#include "octo_server/live/event_hub.hpp"
#include "octo_server/live/http.hpp"
#include "octo_server/live/live_page.hpp"
#include "octo_server/live/map.hpp"
#include "octo_server/live/mapper.hpp"
#include "octo_server/live/saver.hpp"
#include "octo_server/run/source_factory.hpp"
#include "octo_server/viewer/map_views.hpp"
#include "octo_server/viewer/standalone.hpp"
#include "support/live_http_fixture.hpp"

// Last: httplib.h pulls in <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace omni {
namespace {

namespace fs = std::filesystem;
const std::string kRoot = OMNI_SOURCE_DIR;

class LiveViewer : public test::LiveServerFixture {
 protected:
  void SetUp() override {
    start("127.0.0.1");
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
    client_->set_read_timeout(60, 0);
  }
  void TearDown() override {
    LiveServerFixture::TearDown();
    mapper_->stop();
  }
  nlohmann::json status() {
    auto res = client_->Get("/status");
    return res ? nlohmann::json::parse(res->body) : nlohmann::json();
  }
  // Polls /status (every 20 ms, up to 60 s) until pred(status) holds; returns whether it did.
  bool wait_status(const std::function<bool(const nlohmann::json&)>& pred) {
    for (int i = 0; i < 3000; ++i) {
      if (pred(status())) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  std::unique_ptr<httplib::Client> client_;
};

std::vector<unsigned char> grey_pixels(const std::string& png_bytes, int& width, int& height) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, png_bytes.data(), png_bytes.size())) return {};
  png.format = PNG_FORMAT_GRAY;
  std::vector<unsigned char> out(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, out.data(), 0, nullptr)) return {};
  width = static_cast<int>(png.width);
  height = static_cast<int>(png.height);
  return out;
}

TEST_F(LiveViewer, RootServesTheViewerPage) {
  auto res = client_->Get("/");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->get_header_value("Content-Type"), "text/html; charset=utf-8");
  EXPECT_NE(res->body.find("<canvas id=\"slice\""), std::string::npos);
  EXPECT_NE(res->body.find("window.OMNI_EMBEDDED = null;"), std::string::npos);
  EXPECT_EQ(res->body.find("src=\"http"), std::string::npos);
  auto post = client_->Post("/", "", "application/json");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 405);
}

TEST_F(LiveViewer, SlicePngIsThePgmWithItsPlaceInHeaders) {
  auto png = client_->Get("/slice.png");
  auto pgm = client_->Get("/slice.pgm");
  auto yaml = client_->Get("/slice.yaml");
  ASSERT_TRUE(png && pgm && yaml);
  ASSERT_EQ(png->status, 200);
  EXPECT_EQ(png->get_header_value("Content-Type"), "image/png");
  EXPECT_EQ(png->get_header_value("X-Map-Version"), pgm->get_header_value("X-Map-Version"));
  int w = 0, h = 0;
  const std::vector<unsigned char> pixels = grey_pixels(png->body, w, h);
  ASSERT_FALSE(pixels.empty());
  // The PGM's pixels after its header "P5\nW H\n255\n".
  const std::string header = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
  ASSERT_EQ(pgm->body.rfind(header, 0), 0u);
  EXPECT_EQ(pgm->body.substr(header.size()), std::string(pixels.begin(), pixels.end()));
  EXPECT_NE(std::find(pixels.begin(), pixels.end(), 0), pixels.end());  // the occupied voxel
  const double ox = std::stod(png->get_header_value("X-Slice-Origin-X-M"));
  const double oy = std::stod(png->get_header_value("X-Slice-Origin-Y-M"));
  EXPECT_DOUBLE_EQ(std::stod(png->get_header_value("X-Slice-Resolution-M")), config_.map.resolution_m);
  EXPECT_LE(ox, 1.01);
  EXPECT_GT(ox + w * config_.map.resolution_m, 1.01);
  EXPECT_LE(oy, 2.01);
  EXPECT_NE(yaml->body.find("origin: [" + nlohmann::json(ox).dump()), std::string::npos) << yaml->body;
}

TEST_F(LiveViewer, VoxelsBinHoldsTheOccupiedVoxelsOfItsVersion) {
  auto res = client_->Get("/voxels.bin");
  ASSERT_TRUE(res && res->status == 200);
  EXPECT_EQ(res->get_header_value("X-Map-Version"), std::to_string(map_->version()));
  EXPECT_EQ(res->get_header_value("X-Voxel-Count"), "1");
  ASSERT_EQ(res->body.size(), kVoxelFloats * sizeof(float));
  float v[kVoxelFloats];
  std::memcpy(v, res->body.data(), sizeof v);
  const octomap::OcTree& tree = map_->unguarded().tree();
  const octomap::OcTreeKey k = tree.coordToKey(1.01, 2.01, 0.11);
  EXPECT_FLOAT_EQ(v[0], static_cast<float>(tree.keyToCoord(k[0])));
  EXPECT_FLOAT_EQ(v[1], static_cast<float>(tree.keyToCoord(k[1])));
  EXPECT_FLOAT_EQ(v[2], static_cast<float>(tree.keyToCoord(k[2])));
  EXPECT_FLOAT_EQ(v[3], 3.0f);
  EXPECT_DOUBLE_EQ(std::stod(res->get_header_value("X-Voxel-Size-M")), config_.map.resolution_m);

  map_->write([](RadarMap& m) { m.add_evidence(Vec3(-1.01, 0.51, 0.11), 1.0, 1.0f); });
  auto again = client_->Get("/voxels.bin");
  ASSERT_TRUE(again && again->status == 200);
  EXPECT_EQ(again->get_header_value("X-Map-Version"), std::to_string(map_->version()));
  EXPECT_EQ(again->body.size(), 2 * kVoxelFloats * sizeof(float));
}

TEST_F(LiveViewer, PathJsonListsThePosesMapped) {
  auto empty = client_->Get("/path.json");
  ASSERT_TRUE(empty && empty->status == 200);
  EXPECT_EQ(nlohmann::json::parse(empty->body)["count"], 0);
  mapper_->start();
  ASSERT_TRUE(mapper_->wait_done(120));
  auto res = client_->Get("/path.json");
  ASSERT_TRUE(res && res->status == 200);
  const nlohmann::json j = nlohmann::json::parse(res->body);
  EXPECT_EQ(j["frame"], "world");
  const auto& poses = j["poses"];
  ASSERT_GT(poses.size(), 20u);  // 4 m in 2 cm steps at least
  EXPECT_EQ(j["count"], poses.size());
  for (std::size_t i = 1; i < poses.size(); ++i) EXPECT_GT(poses[i][0].get<double>(), poses[i - 1][0].get<double>());
  // The scene drives 4 m along +x from the origin; the last pose is the last frame's.
  EXPECT_NEAR(poses[0][1].get<double>(), 0.0, 0.05);
  EXPECT_NEAR(poses.back()[1].get<double>(), 4.0, 0.05);
  EXPECT_NEAR(poses.back()[2].get<double>(), 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(poses.back()[0].get<double>(), mapper_->status().last_stamp_s);
}

// The data a PREFIX.html embeds (window.OMNI_EMBEDDED), parsed; throws when the page has none.
nlohmann::json embedded_data(const std::string& html) {
  const std::string marker = "window.OMNI_EMBEDDED = ";
  const std::size_t start = html.find(marker);
  const std::size_t end = html.find(";</script>", start);
  if (start == std::string::npos || end == std::string::npos) throw std::runtime_error("no embedded data");
  return nlohmann::json::parse(html.substr(start + marker.size(), end - start - marker.size()));
}

std::string file_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST_F(LiveViewer, SaveWritesTheViewerPageOfTheMapSavedAndPath) {
  saver_->set_page(live_page_writer(*mapper_, *source_));
  auto res = client_->Post("/save", R"({"prefix": "with_page"})", "application/json");
  ASSERT_TRUE(res && res->status == 200) << (res ? res->body : "no reply");
  const nlohmann::json reply = nlohmann::json::parse(res->body);
  const fs::path html_path = dir_ / "maps" / "with_page.html";
  ASSERT_EQ(reply["files"].size(), 7u);
  EXPECT_EQ(reply["files"].back(), html_path.string());
  const std::string html = file_text(html_path);
  EXPECT_EQ(html.rfind("<!doctype html>", 0), 0u);
  EXPECT_NE(html.find("</html>", html.size() - 16), std::string::npos);
  for (const auto& f : fs::directory_iterator(dir_ / "maps"))
    EXPECT_EQ(f.path().filename().string().find(".tmp."), std::string::npos) << f.path();
  // The fixture's one voxel (intensity 3), the scene still running: no truth, no path yet.
  nlohmann::json d = embedded_data(html);
  EXPECT_EQ(d["title"], "with_page");
  EXPECT_EQ(d["voxels"]["count"], 1);
  EXPECT_EQ(base64(voxel_bytes(*map_->shared_snapshot().map)), d["voxels"]["base64"]);
  EXPECT_EQ(d["path"]["count"], 0);
  EXPECT_TRUE(d["truth"].is_null());
  EXPECT_TRUE(d["summary"].is_object());

  // Once the scene is mapped: its path and its truth outline are in the next page.
  mapper_->start();
  ASSERT_TRUE(mapper_->wait_done(120));
  res = client_->Post("/save", R"({"prefix": "with_page"})", "application/json");
  ASSERT_TRUE(res && res->status == 200) << (res ? res->body : "no reply");
  d = embedded_data(file_text(html_path));
  EXPECT_EQ(d["path"], mapper_->path().to_json());
  EXPECT_GT(d["path"]["count"].get<int>(), 20);
  ASSERT_TRUE(d["truth"].is_array());
  EXPECT_EQ(d["truth"].size(), source_->truth()->objects.size());
  EXPECT_GT(d["voxels"]["count"].get<int>(), 1);
}

TEST_F(LiveViewer, APageThatCannotBeWrittenFailsTheSaveNamingItAndKeepsTheSet) {
  saver_->set_page(live_page_writer(*mapper_, *source_));
  const fs::path html_path = dir_ / "maps" / "blocked.html";
  fs::create_directories(html_path / "inside");  // a folder where the page goes: the rename fails
  auto res = client_->Post("/save", R"({"prefix": "blocked"})", "application/json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 500);
  EXPECT_NE(res->body.find("blocked.html"), std::string::npos) << res->body;
  for (const char* suffix : {".bt", ".ot", ".pcd", "_slice.pgm", "_slice.yaml", "_report.json"})
    EXPECT_TRUE(fs::exists(dir_ / "maps" / (std::string("blocked") + suffix))) << suffix;
  EXPECT_TRUE(fs::is_directory(html_path / "inside"));
  for (const auto& f : fs::directory_iterator(dir_ / "maps"))
    EXPECT_EQ(f.path().filename().string().find(".tmp."), std::string::npos) << f.path();
  EXPECT_EQ(saver_->status().failures, 1);
}

TEST_F(LiveViewer, ResetForgetsThePath) {
  mapper_->start();
  ASSERT_TRUE(mapper_->wait_done(120));
  auto before = client_->Get("/path.json");
  ASSERT_TRUE(before && before->status == 200);
  ASSERT_GT(nlohmann::json::parse(before->body)["count"].get<int>(), 20);
  auto reset = client_->Post("/reset", "", "application/json");
  ASSERT_TRUE(reset && reset->status == 200);
  auto after = client_->Get("/path.json");
  ASSERT_TRUE(after && after->status == 200);
  EXPECT_EQ(nlohmann::json::parse(after->body)["count"], 0);
  auto voxels = client_->Get("/voxels.bin");
  ASSERT_TRUE(voxels && voxels->status == 200);
  EXPECT_TRUE(voxels->body.empty());
}

// An SSE reader on its own thread: collects "event: NAME\ndata: DATA\n\n" until stopped.
class EventReader {
 public:
  EventReader(std::uint16_t port) : client_("127.0.0.1", port) {
    client_.set_read_timeout(60, 0);
    thread_ = std::thread([this] {
      client_.Get("/events", [this](const char* data, std::size_t n) {
        std::lock_guard lock(mutex_);
        buffer_.append(data, n);
        for (std::size_t end; (end = buffer_.find("\n\n")) != std::string::npos; buffer_.erase(0, end + 2)) {
          const std::string e = buffer_.substr(0, end);
          const std::size_t nl = e.find('\n');
          events_.push_back({e.substr(7, nl - 7), nlohmann::json::parse(e.substr(nl + 7))});
        }
        cv_.notify_all();
        return !stop_;
      });
      std::lock_guard lock(mutex_);
      ended_ = true;
      cv_.notify_all();
    });
  }
  ~EventReader() { stop(); }
  void stop() {
    stop_ = true;
    client_.stop();
    if (thread_.joinable()) thread_.join();
  }
  // Waits up to 60 s for an event matching pred; returns it (null json when none came).
  nlohmann::json wait_for(const std::string& name, const std::function<bool(const nlohmann::json&)>& pred) {
    std::unique_lock lock(mutex_);
    nlohmann::json found;
    cv_.wait_for(lock, std::chrono::seconds(60), [&] {
      for (const auto& [n, data] : events_)
        if (n == name && pred(data)) return found = data, true;
      return ended_;
    });
    return found;
  }

 private:
  httplib::Client client_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::string buffer_;
  std::vector<std::pair<std::string, nlohmann::json>> events_;
  std::atomic<bool> stop_{false};
  bool ended_ = false;
  std::thread thread_;
};

TEST_F(LiveViewer, EventsAnnounceMapVersionsAndStatus) {
  EventReader reader(port_);
  const unsigned long v0 = map_->version();
  // The greeting: the current version and the status.
  EXPECT_EQ(reader.wait_for("map", [&](const auto& d) { return d["version"] == v0; })["version"], v0);
  EXPECT_TRUE(reader.wait_for("status", [](const auto& d) { return d.contains("frames"); }).is_object());
  ASSERT_TRUE(wait_status([](const auto& s) { return s["events"]["clients"] == 1; }));
  map_->write([](RadarMap& m) { m.add_evidence(Vec3(-1.01, 0.51, 0.11), 1.0, 1.0f); });
  const nlohmann::json changed = reader.wait_for("map", [&](const auto& d) { return d["version"] == v0 + 1; });
  ASSERT_TRUE(changed.is_object());
  EXPECT_TRUE(changed["changed_ms"].is_number());
  // Status events keep coming, each with the counters of the stream itself.
  EXPECT_TRUE(reader.wait_for("status", [](const auto& d) { return d["events"]["events_published"] > 1; }).is_object());
  reader.stop();
  // A closed stream is noticed at its next event and counted.
  ASSERT_TRUE(wait_status([](const auto& s) { return s["events"]["clients"] == 0; }));
  EXPECT_EQ(status()["events"]["disconnected"], 1);
  EXPECT_EQ(status()["events"]["dropped_slow"], 0);
}

TEST_F(LiveViewer, EventStreamsOverTheLimitAreRefused) {
  std::vector<std::unique_ptr<EventReader>> readers;
  for (std::size_t i = 0; i < kEventMaxClients; ++i) readers.push_back(std::make_unique<EventReader>(port_));
  ASSERT_TRUE(wait_status([](const auto& s) { return s["events"]["clients"] == kEventMaxClients; }));
  auto res = client_->Get("/events");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 503);
  EXPECT_NE(res->body.find("too many event streams"), std::string::npos);
  EXPECT_EQ(status()["events"]["refused"], 1);  // and the other routes still answer
  readers.clear();
}

TEST(EventHub, ASlowClientIsDroppedNotWaitedFor) {
  EventHub hub(2, 4);
  auto slow = hub.subscribe(), fast = hub.subscribe();
  ASSERT_TRUE(slow && fast);
  EXPECT_EQ(hub.subscribe(), nullptr);  // over max_clients
  for (int i = 0; i < 100; ++i) {       // nobody reads `slow`; publishing goes on regardless
    hub.publish("map", "{\"version\": " + std::to_string(i) + "}");
    const std::optional<std::string> got = hub.next(*fast, std::chrono::milliseconds(0));
    ASSERT_TRUE(got);
    EXPECT_EQ(*got, "event: map\ndata: {\"version\": " + std::to_string(i) + "}\n\n");
  }
  EXPECT_EQ(hub.next(*slow, std::chrono::milliseconds(0)), std::nullopt);  // dropped: its stream ends
  nlohmann::json s = hub.stats();
  EXPECT_EQ(s["dropped_slow"], 1);
  EXPECT_EQ(s["refused"], 1);
  EXPECT_EQ(s["events_published"], 100);
  hub.unsubscribe(slow);
  EXPECT_EQ(hub.stats()["disconnected"], 0);                                // counted once, as slow
  EXPECT_EQ(hub.next(*fast, std::chrono::milliseconds(0)), std::string());  // nothing waiting
  hub.unsubscribe(fast);
  s = hub.stats();
  EXPECT_EQ(s["disconnected"], 1);
  EXPECT_EQ(s["clients"], 0);
  auto late = hub.subscribe();
  ASSERT_TRUE(late);
  hub.close();
  EXPECT_EQ(hub.next(*late, std::chrono::milliseconds(1000)), std::nullopt);
  EXPECT_EQ(hub.subscribe(), nullptr);
}

}  // namespace
}  // namespace omni
