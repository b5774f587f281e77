// RadarMap::add_free_region (misses over a solid region, by whole blocks where exact) against
// add_miss once per voxel whose centre is in the region: the same voxels with the same log-odds,
// through unknown space, free and clamped pruned blocks, occupied voxels and blocks and voxels
// with hit directions. So an occupied voxel is never lowered from a block coarser than the voxel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <tuple>

#include "octo_server/map/radar_map.hpp"

namespace omni {
namespace {

using Voxels = std::map<std::tuple<int, int, int>, float>;  // finest key -> log-odds

Voxels voxels_of(const octomap::OcTree& tree) {
  Voxels out;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const float v = it->getLogOdds();
    for_each_finest_key(tree, it, [&](const octomap::OcTreeKey& k) { out[{k[0], k[1], k[2]}] = v; });
  }
  return out;
}

// A spherical shell a <= |x - c| <= b cut by the plane z <= z_max: exact for boxes.
class ShellRegion : public RadarMap::FreeRegion {
 public:
  ShellRegion(const Vec3& c, double a, double b, double z_max) : c_(c), a_(a), b_(b), z_max_(z_max) {}
  Part classify(const Vec3& centre, double half_m) const override {
    const Vec3 lo = centre.array() - half_m, hi = centre.array() + half_m;
    const Vec3 nearest = c_.cwiseMax(lo).cwiseMin(hi);
    const double d_min = (nearest - c_).norm();
    const Vec3 far = (c_ - lo).cwiseAbs().cwiseMax((c_ - hi).cwiseAbs());
    const double d_max = far.norm();
    if (d_max < a_ || d_min > b_ || lo.z() > z_max_) return Part::Outside;
    if (d_min >= a_ && d_max <= b_ && hi.z() <= z_max_) return Part::Inside;
    return half_m > 0.0 ? Part::Partial : Part::Outside;  // a point is in or out
  }
  const Vec3& centre() const { return c_; }
  double outer() const { return b_; }

 private:
  Vec3 c_;
  double a_, b_, z_max_;
};

// add_miss on every voxel not at the free clamp whose block `block` voxels wide (aligned as the tree's) lies in the
// region (block 1: every voxel whose centre does).
std::size_t per_voxel(RadarMap& map, const ShellRegion& region, double weight, int block) {
  const octomap::OcTree& tree = map.tree();
  const double res = tree.getResolution();
  std::size_t applied = 0;
  octomap::OcTreeKey lo, hi;
  const Vec3 c = region.centre();
  const double r = region.outer() + res;
  tree.coordToKeyChecked(c.x() - r, c.y() - r, c.z() - r, lo);
  tree.coordToKeyChecked(c.x() + r, c.y() + r, c.z() + r, hi);
  for (unsigned x = lo[0]; x <= hi[0]; ++x)
    for (unsigned y = lo[1]; y <= hi[1]; ++y)
      for (unsigned z = lo[2]; z <= hi[2]; ++z) {
        const Vec3 p(tree.keyToCoord(static_cast<octomap::key_type>(x)),
                     tree.keyToCoord(static_cast<octomap::key_type>(y)),
                     tree.keyToCoord(static_cast<octomap::key_type>(z)));
        const auto b = static_cast<unsigned>(block);
        const auto corner = [&](unsigned k) { return tree.keyToCoord(static_cast<octomap::key_type>(k / b * b)); };
        const Vec3 block_centre = Vec3(corner(x), corner(y), corner(z)).array() + 0.5 * (block - 1) * res;
        if (region.classify(block_centre, 0.5 * (block - 1) * res) != RadarMap::FreeRegion::Part::Inside) continue;
        // A voxel at the free clamp is neither updated nor counted (add_free_region skips it).
        const octomap::OcTreeNode* node = tree.search(octomap::OcTreeKey(
            static_cast<octomap::key_type>(x), static_cast<octomap::key_type>(y), static_cast<octomap::key_type>(z)));
        if (node && node->getLogOdds() <= tree.getClampingThresMinLog()) continue;
        applied += map.add_miss(p, weight, p - c) ? 1 : 0;
      }
  return applied;
}

void expect_same(const RadarMap& a, const RadarMap& b, const char* when) {
  EXPECT_EQ(voxels_of(a.tree()), voxels_of(b.tree())) << when;
  EXPECT_EQ(a.n_misses_out_of_view(), b.n_misses_out_of_view()) << when;
}

class FreeRegionBoundary : public ::testing::TestWithParam<int> {};

TEST_P(FreeRegionBoundary, SameVoxelsAsOneMissPerVoxel) {
  const int boundary = GetParam();
  MapOptions options;
  options.resolution_m = 0.05;
  RadarMap one(options), blocks(options);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0), w(0.3, 1.0);
  std::size_t applied_total = 0;
  for (int step = 0; step < 24; ++step) {
    // Hits with directions first (some voxels then refuse misses from the side), and a few
    // strong ones that prune into occupied blocks.
    for (int h = 0; h < 30; ++h) {
      const Vec3 p(u(rng), u(rng), 0.5 * u(rng));
      const Vec3 view = (h % 2) ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
      one.add_evidence(p, 0.8, 1.0f, view);
      blocks.add_evidence(p, 0.8, 1.0f, view);
    }
    if (step % 6 == 0) {
      for (int x = 0; x < 2; ++x)
        for (int y = 0; y < 2; ++y)
          for (int z = 0; z < 2; ++z) {
            const Vec3 p = Vec3(0.2 + 0.05 * x, -0.3 + 0.05 * y, 0.1 + 0.05 * z) + Vec3(0.0, 0.02 * step, 0.0);
            for (int k = 0; k < 8; ++k) {
              one.add_evidence(p, 1.0, 1.0f);
              blocks.add_evidence(p, 1.0, 1.0f);
            }
          }
    }
    if (step % 5 == 4) {
      one.prune();
      blocks.prune();
    }
    const Vec3 sensor(0.04 * step - 0.5, 0.01 * step, 0.02 * step - 0.1);
    const ShellRegion region(sensor, 0.2 + 0.01 * step, 0.9 + 0.03 * (step % 7), 0.3 - 0.02 * step);
    const double weight = w(rng);
    const std::size_t applied = per_voxel(one, region, weight, boundary);
    std::size_t refused = 0;
    EXPECT_EQ(blocks.add_free_region(region, weight, sensor, boundary, &refused), applied) << step;
    applied_total += applied;
    if (step % 8 == 7) expect_same(one, blocks, "unpruned");
  }
  EXPECT_GT(applied_total, 20000u);
  EXPECT_GT(blocks.n_misses_out_of_view(), 0u);
  expect_same(one, blocks, "end");
  one.prune();
  blocks.prune();
  expect_same(one, blocks, "pruned");
  EXPECT_EQ(one.tree().size(), blocks.tree().size());
  // Blocks were there to be taken whole: pruned free leaves at the clamp.
  bool clamped_block = false;
  for (auto it = blocks.tree().begin_leafs(), end = blocks.tree().end_leafs(); it != end; ++it)
    clamped_block = clamped_block || (it.getDepth() < 15 && it->getLogOdds() <= blocks.tree().getClampingThresMinLog());
  EXPECT_TRUE(clamped_block);
}

INSTANTIATE_TEST_SUITE_P(Edges, FreeRegionBoundary, ::testing::Values(1, 2, 4, 8));

// An occupied pruned block (8 voxels at the hit clamp) wholly inside the region: each of its voxels
// takes one voxel's miss, not the block at once, and a voxel hit from the side keeps its value.
TEST(FreeRegion, OccupiedVoxelsAreNeverLoweredByACoarserBlock) {
  MapOptions options;
  options.resolution_m = 0.05;
  RadarMap map(options), reference(options);
  const Vec3 sensor(0.0, 0.0, 0.0);
  for (RadarMap* m : {&map, &reference}) {
    for (int x = 0; x < 2; ++x)
      for (int y = 0; y < 2; ++y)
        for (int z = 0; z < 2; ++z)
          for (int k = 0; k < 10; ++k)
            m->add_evidence(Vec3(0.525 + 0.05 * x, 0.025 + 0.05 * y, 0.025 + 0.05 * z), 1.0, 1.0f);
    m->add_evidence(Vec3(0.525, 0.525, 0.025), 1.0, 1.0f, Vec3(-1, 0, 0));  // seen from +x only
    m->prune();
  }
  bool occupied_block = false;
  for (auto it = map.tree().begin_leafs(), end = map.tree().end_leafs(); it != end; ++it)
    occupied_block = occupied_block || (it.getDepth() == 15 && it->getLogOdds() > 0.0f);
  ASSERT_TRUE(occupied_block);
  const ShellRegion region(sensor, 0.1, 1.2, 1.0);
  const double weight = 0.5;
  std::size_t refused = 0;
  EXPECT_EQ(map.add_free_region(region, weight, sensor, 1, &refused), per_voxel(reference, region, weight, 1));
  EXPECT_EQ(refused, 1u);  // the voxel seen from +x, looked at from the sensor along +x +y
  expect_same(map, reference, "occupied block");
  const float hit_max = map.tree().getClampingThresMaxLog();
  const auto v = voxels_of(map.tree());
  const octomap::OcTreeKey k = map.tree().coordToKey(0.525, 0.025, 0.025);
  EXPECT_FLOAT_EQ(v.at({k[0], k[1], k[2]}), hit_max + static_cast<float>(weight * map.tree().getProbMissLog()));
  const octomap::OcTreeKey side = map.tree().coordToKey(0.525, 0.525, 0.025);
  EXPECT_GT(v.at({side[0], side[1], side[2]}), 0.0f);
}

TEST(FreeRegion, NothingOutsideTheRegionAndBadArgumentsThrow) {
  MapOptions options;
  RadarMap map(options);
  const ShellRegion region(Vec3(1, 2, 0.5), 0.3, 0.8, 10.0);
  EXPECT_GT(map.add_free_region(region, 0.4, Vec3(1, 2, 0.5), 4), 0u);
  for (auto it = map.tree().begin_leafs(), end = map.tree().end_leafs(); it != end; ++it) {
    const double half = 0.5 * (it.getSize() - options.resolution_m);
    EXPECT_EQ(region.classify(Vec3(it.getX(), it.getY(), it.getZ()), half), RadarMap::FreeRegion::Part::Inside);
  }
  EXPECT_THROW(map.add_free_region(region, 0.0, Vec3::Zero(), 4), std::invalid_argument);
  EXPECT_THROW(map.add_free_region(region, 0.4, Vec3::Zero(), 3), std::invalid_argument);
  EXPECT_THROW(map.add_free_region(region, 0.4, Vec3::Zero(), 512), std::invalid_argument);
  const ShellRegion nowhere(Vec3(1, 2, 0.5), 0.3, 0.8, -10.0);
  RadarMap empty(options);
  EXPECT_EQ(empty.add_free_region(nowhere, 0.4, Vec3::Zero(), 1), 0u);
  EXPECT_EQ(empty.tree().size(), 0u);
}

}  // namespace
}  // namespace omni
