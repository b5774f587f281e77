// 2D slice of the OcTree: cell states, the z band, alignment with OctoMap's voxel keys.
#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "octo_server/map/slice.hpp"

namespace omni {
namespace {

constexpr double kRes = 0.1;

// Voxel centre of integer voxel index i along one axis (OctoMap: (i + 0.5) * res).
double centre(int i) {
  return (i + 0.5) * kRes;
}

void set_voxel(octomap::OcTree& tree, int ix, int iy, int iz, bool occupied) {
  tree.updateNode(
      octomap::point3d(static_cast<float>(centre(ix)), static_cast<float>(centre(iy)), static_cast<float>(centre(iz))),
      occupied);
}

TEST(Slice, OccupiedFreeUnknown) {
  octomap::OcTree tree(kRes);
  set_voxel(tree, 0, 0, 1, true);
  set_voxel(tree, 2, 0, 1, false);
  set_voxel(tree, 0, 2, 1, false);  // a free voxel below an occupied one in the same column
  set_voxel(tree, 0, 2, 3, true);
  const SliceGrid g = make_slice(tree, 0.0, 0.5);
  ASSERT_EQ(g.width, 3);
  ASSERT_EQ(g.height, 3);
  ASSERT_EQ(g.cells.size(), 9u);
  EXPECT_EQ(g.at(0, 0), SliceGrid::kOccupied);
  EXPECT_EQ(g.at(1, 0), SliceGrid::kUnknown);
  EXPECT_EQ(g.at(2, 0), SliceGrid::kFree);
  EXPECT_EQ(g.at(0, 2), SliceGrid::kOccupied);  // occupied wins over free in the band
  EXPECT_EQ(g.at(1, 1), SliceGrid::kUnknown);
  EXPECT_EQ(g.at(-1, 0), SliceGrid::kUnknown);  // outside the grid
  EXPECT_EQ(g.at(3, 3), SliceGrid::kUnknown);
}

TEST(Slice, ZBandExcludesVoxelsOutsideIt) {
  octomap::OcTree tree(kRes);
  set_voxel(tree, 0, 0, 9, true);    // z centre 0.95: above the band
  set_voxel(tree, 1, 0, -1, false);  // z centre -0.05: below the band
  set_voxel(tree, 2, 0, 2, false);   // in the band
  set_voxel(tree, 2, 0, 8, true);    // same column, above the band
  const SliceGrid g = make_slice(tree, 0.0, 0.5);
  ASSERT_EQ(g.width, 3);  // the bounding box still spans every leaf
  EXPECT_EQ(g.at(0, 0), SliceGrid::kUnknown);
  EXPECT_EQ(g.at(1, 0), SliceGrid::kUnknown);
  EXPECT_EQ(g.at(2, 0), SliceGrid::kFree);
  // The band is inclusive on voxel centres.
  EXPECT_EQ(make_slice(tree, tree.keyToCoord(tree.coordToKey(0.95)), 2.0).at(0, 0), SliceGrid::kOccupied);
  EXPECT_EQ(make_slice(tree, -1.0, tree.keyToCoord(tree.coordToKey(-0.05))).at(1, 0), SliceGrid::kFree);
  EXPECT_EQ(make_slice(tree, 0.0, 0.94).at(0, 0), SliceGrid::kUnknown);
  EXPECT_THROW(make_slice(tree, 0.5, 0.0), std::invalid_argument);
}

TEST(Slice, CellsAlignWithVoxelKeys) {
  octomap::OcTree tree(0.025);
  const std::vector<octomap::point3d> points = {
      {-1.2345f, 0.987f, 0.1f}, {0.0f, 0.0f, 0.1f}, {2.5f, -3.0001f, 0.2f}, {-0.0124f, 0.0126f, 0.3f}};
  for (const auto& p : points) tree.updateNode(p, true);
  const SliceGrid g = make_slice(tree, 0.0, 0.5);
  EXPECT_DOUBLE_EQ(g.resolution_m, 0.025);
  for (const auto& p : points) {
    const octomap::OcTreeKey k = tree.coordToKey(p);
    const int ix = static_cast<int>(std::floor((p.x() - g.origin_x_m) / g.resolution_m));
    const int iy = static_cast<int>(std::floor((p.y() - g.origin_y_m) / g.resolution_m));
    EXPECT_EQ(g.at(ix, iy), SliceGrid::kOccupied);
    EXPECT_NEAR(g.center(ix, iy).x(), tree.keyToCoord(k[0]), 1e-9);
    EXPECT_NEAR(g.center(ix, iy).y(), tree.keyToCoord(k[1]), 1e-9);
  }
  // The corners are voxel boundaries: origin + i * res hits OctoMap's grid lines.
  EXPECT_NEAR(std::remainder(g.origin_x_m, 0.025), 0.0, 1e-9);
  EXPECT_NEAR(std::remainder(g.origin_y_m, 0.025), 0.0, 1e-9);
  EXPECT_EQ(g.width, tree.coordToKey(2.5) - tree.coordToKey(-1.2345) + 1);
}

TEST(Slice, PrunedLeavesCoverTheirFootprint) {
  octomap::OcTree tree(kRes);
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 4; ++y)
      for (int z = 0; z < 4; ++z) set_voxel(tree, x, y, z, true);
  set_voxel(tree, 5, 5, 0, false);
  tree.prune();
  unsigned min_depth = tree.getTreeDepth();
  for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it) min_depth = std::min(min_depth, it.getDepth());
  ASSERT_LE(min_depth, tree.getTreeDepth() - 2);               // the 4x4x4 block is one leaf
  const SliceGrid g = make_slice(tree, centre(3), centre(3));  // only the block's top layer
  ASSERT_EQ(g.width, 6);
  ASSERT_EQ(g.height, 6);
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 4; ++y) EXPECT_EQ(g.at(x, y), SliceGrid::kOccupied) << x << "," << y;
  EXPECT_EQ(g.at(4, 4), SliceGrid::kUnknown);
  EXPECT_EQ(g.at(5, 5), SliceGrid::kUnknown);  // its z centre 0.05 is below the band
  EXPECT_EQ(make_slice(tree, 0.0, 0.5).at(5, 5), SliceGrid::kFree);
}

TEST(Slice, EmptyTreeGivesAnEmptyGrid) {
  const octomap::OcTree tree(0.05);
  const SliceGrid g = make_slice(tree, 0.0, 0.5);
  EXPECT_TRUE(g.empty());
  EXPECT_EQ(g.width, 0);
  EXPECT_EQ(g.height, 0);
  EXPECT_TRUE(g.cells.empty());
  EXPECT_DOUBLE_EQ(g.resolution_m, 0.05);
  EXPECT_EQ(g.at(0, 0), SliceGrid::kUnknown);
}

}  // namespace
}  // namespace omni
