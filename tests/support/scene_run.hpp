#pragma once
// Test helpers: map a configuration end to end in process, and the default scene's floors.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "octo_server/config/loader.hpp"
#include "octo_server/run/offline_run.hpp"
#include "octo_server/run/source_factory.hpp"

namespace omni::test {

// Loads `config_file` with `overrides`, opens its source and maps it to the end.
inline RunResult map_config(const std::string& config_file, const std::vector<std::string>& overrides = {},
                            PipelineObserver* observer = nullptr) {
  const AppConfig config = load_config(config_file, overrides);
  auto source = open_source(config.source_uri, config);
  RadarMap map(config.map);
  RunControls controls;
  controls.config_file = config_file;
  controls.observer = observer;
  return run_offline(config, *source, map, controls);
}

// The foundation's floors on the default scene (side_cans): precision >= 0.8, every can found,
// the wall's recall >= 0.8, more than 100 detections mapped.
inline void expect_default_scene_floors(const RunResult& r) {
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

}  // namespace omni::test
