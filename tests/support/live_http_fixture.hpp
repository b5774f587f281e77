#pragma once
// Test fixture: the live HTTP server in process on a unique folder, bound to a given host with
// given http.* options, over a map holding one known occupied voxel (1.01, 2.01, 0.11).

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "octo_server/config/loader.hpp"
#include "octo_server/live/http.hpp"
#include "octo_server/live/map.hpp"
#include "octo_server/live/mapper.hpp"
#include "octo_server/live/saver.hpp"
#include "octo_server/run/source_factory.hpp"

namespace omni::test {

class LiveServerFixture : public ::testing::Test {
 protected:
  // Starts the server on host (port 0) with these configuration overrides.
  void start(const std::string& host, std::vector<std::string> overrides = {}) {
    static std::atomic<int> n{0};
    dir_ = std::filesystem::temp_directory_path() /
           ("omni_http_fx_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_ / "maps");
    overrides.push_back("output.prefix=" + (dir_ / "maps" / "live").string());
    config_ = load_config(std::string(OMNI_SOURCE_DIR) + "/config/default.yaml", overrides);
    source_ = open_source(config_.source_uri, config_);
    map_ = std::make_unique<LiveMap>(std::make_unique<RadarMap>(config_.map));
    map_->write([](RadarMap& m) { m.add_evidence(Vec3(1.01, 2.01, 0.11), 1.0, 3.0f); });
    mapper_ = std::make_unique<LiveMapper>(config_, *source_, *map_, false);
    saver_ = std::make_unique<MapSaver>(config_, *map_,
                                        [](const RadarMap&, const SliceGrid&) { return nlohmann::json::object(); });
    http_ = std::make_unique<LiveHttpServer>(*mapper_, *map_, *saver_, config_.map, config_.http);
    port_ = http_->bind(host, 0);
    http_->start();
  }
  void TearDown() override {
    if (http_) http_->stop();
    if (!dir_.empty()) std::filesystem::remove_all(dir_);
  }

  std::filesystem::path dir_;
  AppConfig config_;
  std::unique_ptr<Source> source_;
  std::unique_ptr<LiveMap> map_;
  std::unique_ptr<LiveMapper> mapper_;
  std::unique_ptr<MapSaver> saver_;
  std::unique_ptr<LiveHttpServer> http_;
  std::uint16_t port_ = 0;
};

}  // namespace omni::test
