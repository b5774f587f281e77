// What fuzz_ot (tests/fuzz/ot) found in `--resume PREFIX.ot`, kept as unit tests: a node stream
// octomap would recurse through without end (too deep, or not there at all) is refused with its
// reason before octomap reads it.
#include <gtest/gtest.h>

#include <string>

#include "octo_server/export/map_resume.hpp"

namespace omni {
namespace {

const std::string kCorpus = std::string(OMNI_SOURCE_DIR) + "/tests/fuzz/ot/corpus/";

MapOptions coarse() {
  MapOptions o;
  o.resolution_m = 0.1;  // the seed's (tests/fuzz/make_seeds.cpp)
  return o;
}

TEST(MapResumeFuzzRegressions, ANodeStreamDeeperThanTheTreeIsRefusedNotRecursedThrough) {
  // The seed map with a flipped bit: a node at the 16th level claims children, and octomap's
  // readNodesRecurs kept recursing past the end of the file until the stack overflowed.
  try {
    (void)load_map_ot(kCorpus + "regression_recursion_stack_overflow.ot", coarse());
    ADD_FAILURE() << "no error";
  } catch (const MapLoadError& e) {
    EXPECT_NE(std::string(e.what()).find("node 43 has children below the tree's 16 levels"), std::string::npos)
        << e.what();
  }
}

TEST(MapResumeFuzzRegressions, AFileEndingInItsDataLineIsRefused) {
  // The "data" line runs to the end of the file (no newline after it): octomap's header skip
  // leaves the stream at its end, and readNodesRecurs recursed on child flags it never read.
  try {
    (void)load_map_ot(kCorpus + "regression_no_node_data.ot", coarse());
    ADD_FAILURE() << "no error";
  } catch (const MapLoadError& e) {
    EXPECT_NE(std::string(e.what()).find("ends in its \"data\" line"), std::string::npos) << e.what();
  }
}

TEST(MapResumeFuzzRegressions, TheSeedMapStillResumes) {
  const auto map = load_map_ot(kCorpus + "small.ot", coarse());
  ASSERT_TRUE(map);
  EXPECT_GT(map->tree().size(), 0u);
}

}  // namespace
}  // namespace omni
