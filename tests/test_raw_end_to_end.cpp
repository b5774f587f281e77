// The default scene mapped from the raw level: packed one-bit echoes -> decoder -> fast range
// transform -> Doppler -> map, with the floors the profile level meets (test_end_to_end.cpp).
#include <gtest/gtest.h>

#include "octo_server/config_loader.hpp"
#include "octo_server/offline_run.hpp"
#include "octo_server/source_factory.hpp"

namespace omni {
namespace {

const std::string kRoot = OMNI_SOURCE_DIR;

RunResult map_default(const std::vector<std::string>& overrides) {
  const std::string file = kRoot + "/config/default.yaml";
  const AppConfig config = load_config(file, overrides);
  auto source = open_source(config.source_uri, config);
  RadarMap map(config.map);
  RunControls controls;
  controls.config_file = file;
  return run_offline(config, *source, map, controls);
}

void expect_floors(const RunResult& r) {
  ASSERT_TRUE(r.quality);
  const Quality& q = *r.quality;
  EXPECT_GE(q.precision, 0.8);
  int cans = 0;
  for (const ObjectQuality& o : q.objects) {
    if (o.kind == ObjectKind::Cylinder && o.name.rfind("can", 0) == 0) {
      ++cans;
      EXPECT_TRUE(o.found) << o.name;
    }
    if (o.kind == ObjectKind::Wall) {
      EXPECT_GE(o.wall_recall, 0.8) << o.name;
    }
  }
  EXPECT_GE(cans, 3);
  EXPECT_GT(r.report["counts"]["mapped"].get<long>(), 100);
}

TEST(RawEndToEnd, DefaultSceneFromPackedEchoesMeetsTheQualityFloors) {
  // The configured 5 ms sweeps (the RIC60A's default), so the default fast transform serves.
  const RunResult r = map_default({"sim.level=raw"});
  std::printf("raw level: precision %.3f\n", r.quality ? r.quality->precision : -1.0);
  expect_floors(r);
}

TEST(RawEndToEnd, RangeTransformAndRawKeysAreConfigurable) {
  const std::string file = kRoot + "/config/default.yaml";
  EXPECT_EQ(load_config(file, {}).range_fft.mode, RangeFftMode::Fast);
  const AppConfig full = load_config(file, {"sim.level=raw", "radar.range_fft=full", "sim.raw_crosstalk_v=0.5"});
  EXPECT_EQ(full.range_fft.mode, RangeFftMode::Full);
  EXPECT_EQ(full.sim.level, SimLevel::Raw);
  EXPECT_DOUBLE_EQ(full.sim.raw_crosstalk_v, 0.5);
  try {
    load_config(file, {"radar.range_fft=fastest"});
    ADD_FAILURE() << "accepted radar.range_fft=fastest";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("radar.range_fft"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_config(file, {"sim.raw_crosstalk_v=4"}), ConfigError);
  // Three receivers are not a RIC60A: the raw level refuses them as a source error (exit 2).
  const AppConfig rx3 = load_config(file, {"sim.level=raw", "sim.receivers=3"});
  EXPECT_THROW(open_source(rx3.source_uri, rx3), SourceError);
}

}  // namespace
}  // namespace omni
