// RadarMap::add_misses (one walk of the tree per observation) against add_miss one voxel at a
// time: the same leaves with the same log-odds, pruned or not, and the same counts, over many
// overlapping batches (with repeated voxels) with hits, hit directions, view-cone refusals,
// clamped and pruned blocks.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <tuple>

#include "octo_server/map/radar_map.hpp"

namespace omni {
namespace {

using Leaves = std::map<std::tuple<int, int, int, int>, float>;  // key, depth -> log-odds

Leaves leaves_of(const octomap::OcTree& tree) {
  Leaves out;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey k = it.getKey();
    out[{k[0], k[1], k[2], static_cast<int>(it.getDepth())}] = it->getLogOdds();
  }
  return out;
}

// A shell of misses (distinct voxels) at ranges r_min .. r_max around `sensor`, in a cone.
std::vector<RadarMap::MissUpdate> shell(const Vec3& sensor, double res, double r_max, std::mt19937& rng) {
  std::vector<RadarMap::MissUpdate> out;
  std::map<std::tuple<long, long, long>, bool> seen;
  std::uniform_real_distribution<double> az(-1.2, 1.2), el(-0.3, 0.3), w(0.5, 1.0);
  const double weight = w(rng);
  for (int i = 0; i < 4000; ++i) {
    const double r = 0.3 + (r_max - 0.3) * (i % 97) / 96.0;
    const double a = az(rng), e = el(rng);
    const Vec3 p = sensor + r * Vec3(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
    const auto key = std::make_tuple(std::lround(std::floor(p.x() / res)), std::lround(std::floor(p.y() / res)),
                                     std::lround(std::floor(p.z() / res)));
    if (seen[key]) continue;
    seen[key] = true;
    const Vec3 c((std::get<0>(key) + 0.5) * res, (std::get<1>(key) + 0.5) * res, (std::get<2>(key) + 0.5) * res);
    out.push_back({c, weight});
  }
  return out;
}

void expect_same(const RadarMap& a, const RadarMap& b, const char* when) {
  EXPECT_EQ(leaves_of(a.tree()), leaves_of(b.tree())) << when;
  EXPECT_EQ(a.tree().size(), b.tree().size()) << when;
  EXPECT_EQ(a.n_updates(), b.n_updates()) << when;
  EXPECT_EQ(a.n_rejected(), b.n_rejected()) << when;
  EXPECT_EQ(a.n_misses_out_of_view(), b.n_misses_out_of_view()) << when;
}

TEST(MissBatch, SameTreeAndCountsAsOneMissAtATime) {
  MapOptions options;
  options.resolution_m = 0.05;
  RadarMap one(options), batch(options);
  std::mt19937 rng(11), hits(12);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  std::size_t applied_total = 0, refused_total = 0;
  for (int step = 0; step < 60; ++step) {
    const Vec3 sensor(0.03 * step, 0.01 * step, 0.2);
    std::vector<RadarMap::MissUpdate> misses = shell(sensor, options.resolution_m, 2.0, rng);
    if (step == 7) misses.push_back({Vec3(1e9, 0, 0), 1.0});  // outside the tree: rejected
    std::size_t applied = 0;
    for (const auto& m : misses) applied += one.add_miss(m.p_world, m.weight, m.p_world - sensor) ? 1 : 0;
    // The batch may repeat voxels (free_space_candidates does): each counts once.
    std::vector<RadarMap::MissUpdate> repeated = misses;
    repeated.insert(repeated.end(), misses.begin(), misses.begin() + std::min<std::ptrdiff_t>(100, misses.size()));
    std::size_t refused = 0;
    EXPECT_EQ(batch.add_misses(repeated, sensor, &refused), applied) << step;
    applied_total += applied;
    refused_total += refused;
    // Hits with directions between the batches (some voxels then refuse misses from the side).
    for (int h = 0; h < 40; ++h) {
      const Vec3 p(u(hits), u(hits), 0.1 * u(hits));
      const Vec3 view = (h % 2) ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
      one.add_evidence(p, 0.8, 1.0f, view);
      batch.add_evidence(p, 0.8, 1.0f, view);
    }
    if (step % 10 == 9) expect_same(one, batch, "unpruned");
  }
  EXPECT_GT(applied_total, 20000u);
  EXPECT_GT(refused_total, 0u);
  EXPECT_EQ(refused_total, batch.n_misses_out_of_view());
  expect_same(one, batch, "unpruned, end");
  one.prune();
  batch.prune();
  expect_same(one, batch, "pruned");
  // Clamped free space was there to be skipped: pruned blocks at the free clamp.
  bool clamped_block = false;
  for (auto it = batch.tree().begin_leafs(), end = batch.tree().end_leafs(); it != end; ++it)
    clamped_block = clamped_block || (it.getDepth() < batch.tree().getTreeDepth() &&
                                      it->getLogOdds() <= batch.tree().getClampingThresMinLog());
  EXPECT_TRUE(clamped_block);
}

TEST(MissBatch, EmptyTreeAndEmptyBatch) {
  MapOptions options;
  RadarMap a(options), b(options);
  EXPECT_EQ(b.add_misses({}, Vec3::Zero()), 0u);
  EXPECT_EQ(b.tree().size(), 0u);
  const std::vector<RadarMap::MissUpdate> m = {{Vec3(0.5, 0.5, 0.5), 1.0}, {Vec3(-0.5, 0.5, 0.5), 1.0}};
  for (const auto& x : m) a.add_miss(x.p_world, x.weight, x.p_world);
  EXPECT_EQ(b.add_misses(m, Vec3::Zero()), 2u);
  expect_same(a, b, "two misses into an empty tree");
}

}  // namespace
}  // namespace omni
