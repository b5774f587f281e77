// The map's key table and validate(): one range per key, the rules, and RadarMap checking both.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "octo_server/map/option_keys.hpp"
#include "octo_server/map/radar_map.hpp"

namespace omni {
namespace {

std::string error_of(const MapOptions& o) {
  try {
    validate(o);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MapOptions, DefaultsAreValid) {
  EXPECT_EQ(error_of(MapOptions{}), "");
}

TEST(MapOptions, ResolutionHasOneRange) {
  MapOptions o;
  o.resolution_m = 1.0;  // the top of (0.001, 1]
  EXPECT_EQ(error_of(o), "");
  o.resolution_m = 2.0;
  EXPECT_EQ(error_of(o), "map.resolution_m: must be in (0.001, 1] (got 2)");
  o.resolution_m = 0.001;
  EXPECT_EQ(error_of(o), "map.resolution_m: must be in (0.001, 1] (got 0.001)");
  EXPECT_THROW(RadarMap{o}, std::invalid_argument);
}

TEST(MapOptions, RulesNameTheirKeys) {
  MapOptions o;
  o.clamp_min = 0.98;
  EXPECT_EQ(error_of(o), "map.clamp_min (0.98) must be < map.clamp_max (0.971)");
  o = MapOptions{};
  o.slice_z_max_m = -1.0;
  EXPECT_EQ(error_of(o), "map.slice_z_min_m (0) must be < map.slice_z_max_m (-1)");
  EXPECT_THROW(RadarMap{o}, std::invalid_argument);
}

TEST(MapOptions, TableDescribesEveryKeyOnce) {
  const auto& keys = map_option_keys();
  ASSERT_EQ(keys.size(), 11u);
  EXPECT_EQ(keys.front().info.path, "resolution_m");
  EXPECT_EQ(keys.front().info.type, "number (0.001, 1]");
  EXPECT_EQ(keys.front().show(MapOptions{}), "0.025");
}

}  // namespace
}  // namespace omni
