// The live HTTP API in process: every route's answer, the error cases (4xx with a JSON reason,
// body size limit, no write outside the map folder), and map files served from one shared
// snapshot per map version, also to concurrent readers while the map changes.
#include <gtest/gtest.h>
#include <octomap/AbstractOcTree.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <vector>

#include "octo_server/config/loader.hpp"
#include "octo_server/live/http.hpp"
#include "octo_server/live/map.hpp"
#include "octo_server/live/mapper.hpp"
#include "octo_server/live/saver.hpp"
#include "octo_server/run/source_factory.hpp"

// Last: httplib.h pulls in <resolv.h>, whose _res macro breaks Eigen headers included after it.
#include <httplib.h>

namespace omni {
namespace {

namespace fs = std::filesystem;
const std::string kRoot = OMNI_SOURCE_DIR;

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

class LiveHttp : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("omni_http_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "maps");
    config_ = load_config(kRoot + "/config/default.yaml", {"output.prefix=" + (dir_ / "maps" / "live").string()});
    source_ = open_source(config_.source_uri, config_);
    map_ = std::make_unique<LiveMap>(std::make_unique<RadarMap>(config_.map));
    // One known occupied voxel to query.
    map_->write([](RadarMap& m) { m.add_evidence(Vec3(1.01, 2.01, 0.11), 1.0, 3.0f); });
    mapper_ = std::make_unique<LiveMapper>(config_, *source_, *map_, false);
    saver_ = std::make_unique<MapSaver>(config_, *map_,
                                        [](const RadarMap&, const SliceGrid&) { return nlohmann::json::object(); });
    http_ = std::make_unique<LiveHttpServer>(*mapper_, *map_, *saver_, config_.map);
    port_ = http_->bind("127.0.0.1", 0);
    http_->start();
    client_ = std::make_unique<httplib::Client>("127.0.0.1", port_);
  }
  void TearDown() override {
    http_->stop();
    fs::remove_all(dir_);
  }

  // The status and parsed JSON body of a request.
  std::pair<int, nlohmann::json> get(const std::string& path) {
    auto res = client_->Get(path.c_str());
    if (!res) return {-1, {}};
    return {res->status, nlohmann::json::parse(res->body, nullptr, false)};
  }
  std::pair<int, nlohmann::json> post(const std::string& path, const std::string& body) {
    auto res = client_->Post(path.c_str(), body, "application/json");
    if (!res) return {-1, {}};
    return {res->status, nlohmann::json::parse(res->body, nullptr, false)};
  }
  // Expects a 4xx with a JSON reason containing `what`.
  void expect_error(const std::pair<int, nlohmann::json>& r, int status, const std::string& what) {
    EXPECT_EQ(r.first, status);
    ASSERT_TRUE(r.second.is_object() && r.second.contains("error")) << r.second.dump();
    EXPECT_NE(r.second["error"].get<std::string>().find(what), std::string::npos) << r.second["error"];
  }

  fs::path dir_;
  AppConfig config_;
  std::unique_ptr<Source> source_;
  std::unique_ptr<LiveMap> map_;
  std::unique_ptr<LiveMapper> mapper_;
  std::unique_ptr<MapSaver> saver_;
  std::unique_ptr<LiveHttpServer> http_;
  std::uint16_t port_ = 0;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(LiveHttp, StatusAndMapFilesAnswer) {
  const auto [code, status] = get("/status");
  ASSERT_EQ(code, 200);
  for (const char* key : {"source", "frames", "queue", "rates", "latency_ms", "pipeline", "map", "saves"})
    EXPECT_TRUE(status.contains(key)) << key;
  EXPECT_EQ(status["source"]["state"], "running");
  EXPECT_EQ(status["map"]["updates"], 1);

  auto bt = client_->Get("/map.bt");
  ASSERT_TRUE(bt && bt->status == 200);
  octomap::OcTree tree(0.1);
  std::istringstream bt_in(bt->body);
  ASSERT_TRUE(tree.readBinary(bt_in));
  EXPECT_EQ(tree.getResolution(), config_.map.resolution_m);
  auto ot = client_->Get("/map.ot");
  ASSERT_TRUE(ot && ot->status == 200);
  std::istringstream ot_in(ot->body);
  std::unique_ptr<octomap::AbstractOcTree> full(octomap::AbstractOcTree::read(ot_in));
  EXPECT_TRUE(full);
  auto pcd = client_->Get("/map.pcd");
  ASSERT_TRUE(pcd && pcd->status == 200);
  EXPECT_EQ(pcd->body.rfind("# .PCD", 0), 0u);
  auto yaml = client_->Get("/slice.yaml");
  ASSERT_TRUE(yaml && yaml->status == 200);
  EXPECT_NE(yaml->body.find("image: \"slice.pgm\""), std::string::npos);
  auto pgm = client_->Get("/slice.pgm");
  ASSERT_TRUE(pgm && pgm->status == 200);
  EXPECT_EQ(pgm->body.rfind("P5\n", 0), 0u);
}

TEST_F(LiveHttp, OccupancyAnswersAndRejectsBadQueries) {
  const auto [code, j] = get("/occupancy?x=1.01&y=2.01&z=0.11");
  ASSERT_EQ(code, 200);
  EXPECT_EQ(j["state"], "occupied");
  EXPECT_NEAR(j["probability"].get<double>(), 0.7, 1e-6);
  EXPECT_NEAR(j["intensity"].get<double>(), 3.0, 1e-9);
  EXPECT_EQ(get("/occupancy?x=-1&y=-1&z=0.11").second["state"], "unknown");
  expect_error(get("/occupancy?x=1&y=2"), 400, "'z'");
  expect_error(get("/occupancy?x=abc&y=2&z=0"), 400, "not a finite number");
  expect_error(get("/occupancy?x=nan&y=2&z=0"), 400, "not a finite number");
  expect_error(get("/occupancy?x=1&x=2&y=2&z=0"), 400, "once");
  expect_error(get("/occupancy?x=1e9&y=0&z=0"), 400, "outside the map");
}

TEST_F(LiveHttp, UnknownPathsAndWrongMethods) {
  expect_error(get("/nothing"), 404, "no such resource");
  expect_error(post("/status", ""), 405, "not allowed");
  expect_error(get("/save"), 405, "not allowed");
  auto put = client_->Put("/status", "{}", "application/json");
  ASSERT_TRUE(put);
  EXPECT_EQ(put->status, 405);
  EXPECT_EQ(put->get_header_value("Allow"), "GET");
  auto del = client_->Delete("/save");
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 405);
  EXPECT_EQ(del->get_header_value("Allow"), "POST");
  auto unknown = client_->Put("/nothing", "{}", "application/json");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
}

TEST_F(LiveHttp, SaveStaysInTheMapFolder) {
  expect_error(post("/save", R"({"prefix": "../evil"})"), 400, "'..'");
  expect_error(post("/save", R"({"prefix": "/tmp/evil"})"), 400, "absolute");
  expect_error(post("/save", R"({"prefix": 5})"), 400, "must be a string");
  expect_error(post("/save", R"({"name": "x"})"), 400, "unknown key 'name'");
  expect_error(post("/save", "not json"), 400, "not valid JSON");
  expect_error(post("/save", "[1, 2]"), 400, "JSON object");
  expect_error(post("/save", std::string(100 * 1024, ' ')), 413, "request body over");
  expect_error(post("/save", R"({"prefix": ")" + std::string(300, 'a') + R"("})"), 400, "at most 200");
  EXPECT_FALSE(fs::exists(dir_ / "evil.bt"));
  EXPECT_FALSE(fs::exists("/tmp/evil.bt"));

  const auto [code, j] = post("/save", R"({"prefix": "good"})");
  ASSERT_EQ(code, 200) << j.dump();
  EXPECT_EQ(j["prefix"], (dir_ / "maps" / "good").string());
  EXPECT_EQ(j["map_version"], map_->version());
  const nlohmann::json report = nlohmann::json::parse(std::ifstream(dir_ / "maps" / "good_report.json"));
  EXPECT_EQ(report["save"]["id"], j["save_id"]);
  for (const char* suffix : {".bt", ".ot", ".pcd", "_slice.pgm", "_slice.yaml", "_report.json"})
    EXPECT_TRUE(fs::exists(dir_ / "maps" / (std::string("good") + suffix))) << suffix;
  EXPECT_EQ(post("/save", "").first, 200);  // the default prefix
  EXPECT_TRUE(fs::exists(dir_ / "maps" / "live.ot"));
}

TEST_F(LiveHttp, ClearBoxAndReset) {
  expect_error(post("/clear_bbox", R"({"min": [0, 0, 0]})"), 400, "'max' is missing");
  expect_error(post("/clear_bbox", R"({"min": [0, 0], "max": [1, 1, 1]})"), 400, "[x, y, z]");
  expect_error(post("/clear_bbox", R"({"min": [0, 0, "a"], "max": [1, 1, 1]})"), 400, "numbers");
  expect_error(post("/clear_bbox", R"({"min": [2, 0, 0], "max": [1, 1, 1]})"), 400, "<=");
  const auto [code, j] = post("/clear_bbox", R"({"min": [0.9, 1.9, 0.0], "max": [1.1, 2.1, 0.2]})");
  ASSERT_EQ(code, 200);
  EXPECT_EQ(j["cleared_voxels"], 1);
  EXPECT_EQ(get("/occupancy?x=1.01&y=2.01&z=0.11").second["state"], "free");
  expect_error(post("/reset", R"({"all": true})"), 400, "unknown key");
  EXPECT_EQ(post("/reset", "").first, 200);
  EXPECT_EQ(get("/occupancy?x=1.01&y=2.01&z=0.11").second["state"], "unknown");
}

// Occupied leaves of a .bt body.
std::size_t occupied_in_bt(const std::string& body) {
  octomap::OcTree tree(0.1);
  std::istringstream in(body);
  if (!tree.readBinary(in)) return static_cast<std::size_t>(-1);
  std::size_t n = 0;
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) n += tree.isNodeOccupied(*it) ? 1 : 0;
  return n;
}

// The POINTS count of a .pcd body's header.
std::size_t points_in_pcd(const std::string& body) {
  const std::size_t at = body.find("\nPOINTS ");
  return at == std::string::npos ? static_cast<std::size_t>(-1) : std::stoul(body.substr(at + 8));
}

TEST_F(LiveHttp, RepeatedGetsShareOneSnapshotUntilAWrite) {
  const auto map_status = [&] { return get("/status").second["map"]; };
  const nlohmann::json s0 = map_status();
  auto a = client_->Get("/map.bt");
  auto b = client_->Get("/map.bt");
  auto pcd = client_->Get("/map.pcd");
  ASSERT_TRUE(a && b && pcd);
  EXPECT_EQ(a->body, b->body);
  EXPECT_EQ(a->get_header_value("X-Map-Version"), std::to_string(map_->version()));
  EXPECT_EQ(b->get_header_value("X-Map-Version"), a->get_header_value("X-Map-Version"));
  const nlohmann::json s1 = map_status();
  EXPECT_EQ(s1["snapshot_copies"].get<long>() - s0["snapshot_copies"].get<long>(), 1);  // one copy for three GETs
  EXPECT_EQ(s1["snapshot_reuses"].get<long>() - s0["snapshot_reuses"].get<long>(), 2);
  EXPECT_EQ(s1["bodies_serialized"].get<long>() - s0["bodies_serialized"].get<long>(), 2);  // .bt and .pcd
  EXPECT_EQ(s1["bodies_reused"].get<long>() - s0["bodies_reused"].get<long>(), 1);
  EXPECT_EQ(s1["version"], map_->version());
  EXPECT_GT(s1["last_snapshot_ms"].get<double>(), 0.0);

  map_->write([](RadarMap& m) { m.add_evidence(Vec3(-2.01, 3.01, 0.11), 1.0, 1.0f); });
  auto c = client_->Get("/map.bt");
  ASSERT_TRUE(c);
  EXPECT_EQ(c->get_header_value("X-Map-Version"), std::to_string(map_->version()));
  EXPECT_NE(c->body, a->body);
  EXPECT_EQ(occupied_in_bt(a->body), 1u);
  EXPECT_EQ(occupied_in_bt(c->body), 2u);  // the new voxel is in
  const nlohmann::json s2 = map_status();
  EXPECT_EQ(s2["snapshot_copies"].get<long>() - s1["snapshot_copies"].get<long>(), 1);
}

TEST_F(LiveHttp, ConcurrentReadersGetWholeVersionsWhileTheMapChanges) {
  // Version 1 (SetUp) holds one occupied voxel; every later write adds kPerWrite more, so the
  // body of version v holds 1 + (v - 1) * kPerWrite occupied voxels.
  constexpr int kPerWrite = 25, kWrites = 60, kReaders = 3;
  ASSERT_EQ(map_->version(), 1u);
  std::atomic<bool> done{false};
  std::atomic<int> answers{0};
  std::mutex failures_mutex;
  std::vector<std::string> failures;
  std::set<unsigned long> versions;  // seen by any reader
  const auto fail = [&](const std::string& what) {
    std::lock_guard lock(failures_mutex);
    failures.push_back(what);
  };
  const auto reader = [&](int id) {
    httplib::Client client("127.0.0.1", port_);
    unsigned long last = 0;
    for (int i = 0; !done.load() || i < 4; ++i) {
      const char* path = (i + id) % 2 ? "/map.bt" : "/map.pcd";
      auto res = client.Get(path);
      if (!res || res->status != 200) {
        fail(std::string(path) + ": no answer");
        continue;
      }
      const unsigned long v = std::stoul(res->get_header_value("X-Map-Version"));
      const std::size_t expected = 1 + (v - 1) * kPerWrite;
      const std::size_t got = path[5] == 'b' ? occupied_in_bt(res->body) : points_in_pcd(res->body);
      if (got != expected || v < last)
        fail(std::string(path) + " version " + std::to_string(v) + ": " + std::to_string(got) + " voxels");
      last = v;
      {
        std::lock_guard lock(failures_mutex);
        versions.insert(v);
      }
      answers.fetch_add(1);
    }
  };
  std::vector<std::thread> readers;
  for (int i = 0; i < kReaders; ++i) readers.emplace_back(reader, i);
  EXPECT_TRUE(yield_until([&] { return answers.load() >= kReaders; }));  // version 1 was read
  for (int k = 0; k < kWrites; ++k) {
    map_->write([&](RadarMap& m) {
      for (int j = 0; j < kPerWrite; ++j) {
        const int n = k * kPerWrite + j;  // 0.1 m apart, away from SetUp's voxel
        m.add_evidence(Vec3(-4.0 + 0.1 * (n % 40) + 0.01, -4.0 + 0.1 * (n / 40) + 0.01, 0.11), 1.0, 1.0f);
      }
    });
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  done = true;
  for (std::thread& t : readers) t.join();
  EXPECT_TRUE(failures.empty()) << failures.size() << " bad answers, first: " << failures.front();
  EXPECT_GE(answers.load(), kReaders * 4);
  EXPECT_GE(versions.size(), 2u);  // the first and the last at least
  const nlohmann::json s = get("/status").second["map"];
  EXPECT_LE(s["snapshot_copies"].get<long>(), kWrites + 1);
}

}  // namespace
}  // namespace omni
