// The default scene mapped end to end through the library (the command: tests/e2e/test_server_cli.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "octo_server/config/loader.hpp"
#include "octo_server/run/offline_run.hpp"
#include "octo_server/run/source_factory.hpp"
#include "support/scene_run.hpp"

namespace omni {
namespace {

namespace fs = std::filesystem;

const std::string kRoot = OMNI_SOURCE_DIR;

using test::map_config;

TEST(EndToEnd, DefaultSceneMeetsTheQualityFloors) {
  const RunResult r = map_config(kRoot + "/config/default.yaml");
  test::expect_default_scene_floors(r);
  ASSERT_TRUE(r.quality);
  EXPECT_GE(r.quality->f1, 0.92);  // F1 0.929 before DOA, fit gates and free space (issue 5: no worse)
}

TEST(EndToEnd, SameSeedSameMap) {
  const RunResult a = map_config(kRoot + "/config/default.yaml");
  const RunResult b = map_config(kRoot + "/config/default.yaml");
  EXPECT_EQ(a.slice.cells, b.slice.cells);
  const RunResult c = map_config(kRoot + "/config/default.yaml", {"sim.seed=2"});
  EXPECT_NE(a.slice.cells, c.slice.cells);
}

}  // namespace
}  // namespace omni
