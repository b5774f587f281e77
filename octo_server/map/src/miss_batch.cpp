// RadarMap::add_misses: one observation's misses applied in a single walk of the OcTree.
//
// OctoMap's updateNode descends from the root for every key and, on the way back, recomputes
// and tries to prune every ancestor (8 children read per level): for the thousands of distinct
// voxels a free-space shell holds, that is most of the mapping's time. Sorted in the tree's own
// order (the child index of every level, root first: a Morton code), the keys of a batch share
// their paths, so one recursive walk visits each touched node once, updates the leaves exactly
// as updateNode does (updateNodeLogOdds: add, clamp), and recomputes and prunes each touched
// inner node once after its children, as updateNode's non-lazy path leaves it. updateNode's
// early abort is kept: a leaf (pruned or not) already at the free clamp is not descended into
// by misses. The leaves and their log-odds are the same as with one updateNode per key.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "octo_server/map/radar_map.hpp"

namespace omni {
namespace {

// Bits 0..7 of v spread to bits 0, 3, .., 21.
constexpr std::array<std::uint64_t, 256> kSpread = [] {
  std::array<std::uint64_t, 256> t{};
  for (unsigned v = 0; v < 256; ++v)
    for (unsigned b = 0; b < 8; ++b) t[v] |= static_cast<std::uint64_t>((v >> b) & 1u) << (3 * b);
  return t;
}();

std::uint64_t spread16(std::uint16_t v) {
  return kSpread[v & 0xFFu] | (kSpread[v >> 8] << 24);
}

// The child index of every level, root first, as one number: bit 3 (15 - level) + axis holds
// bit (15 - level) of key[axis] (OctoMap's computeChildIdx for a 16-level tree).
std::uint64_t traversal_order(const octomap::OcTreeKey& k) {
  return spread16(k[0]) | (spread16(k[1]) << 1) | (spread16(k[2]) << 2);
}

}  // namespace

std::size_t RadarMap::add_misses(const std::vector<MissUpdate>& misses, const Vec3& sensor_world,
                                 std::size_t* out_of_view) {
  // Keys first, in the tree's order, each voxel once (the first of its updates); then
  // add_miss's checks and counts per voxel, then one walk.
  batch_.clear();
  if (misses.size() > std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("RadarMap::add_misses: more than 2^32 misses in one batch");
  for (std::size_t i = 0; i < misses.size(); ++i) {
    const MissUpdate& m = misses[i];
    octomap::OcTreeKey key;
    if (!(std::isfinite(m.weight) && m.weight > 0.0) || !m.p_world.allFinite() ||
        !tree_.coordToKeyChecked(m.p_world.x(), m.p_world.y(), m.p_world.z(), key)) {
      ++n_rejected_;
      continue;
    }
    batch_.push_back({traversal_order(key), key, 0.0f, static_cast<std::uint32_t>(i)});
  }
  // By voxel, then by input (no allocation, unlike stable_sort): unique keeps the first update.
  std::sort(batch_.begin(), batch_.end(), [](const KeyedUpdate& a, const KeyedUpdate& b) {
    return a.order < b.order || (a.order == b.order && a.source < b.source);
  });
  batch_.erase(std::unique(batch_.begin(), batch_.end(),
                           [](const KeyedUpdate& a, const KeyedUpdate& b) { return a.order == b.order; }),
               batch_.end());
  std::size_t applied = 0, skipped = 0;
  const float miss_log = tree_.getProbMissLog();
  std::size_t kept = 0;
  for (KeyedUpdate& u : batch_) {
    const MissUpdate& m = misses[u.source];
    if (!miss_in_view(u.key, m.p_world - sensor_world)) {
      ++n_misses_out_of_view_;
      ++skipped;
      continue;
    }
    ++n_updates_;
    ++applied;
    u.log_odds = static_cast<float>(m.weight * miss_log);
    batch_[kept++] = u;
  }
  batch_.resize(kept);
  if (out_of_view) *out_of_view = skipped;
  apply_batch(batch_, true);
  return applied;
}

void RadarMap::apply_batch(std::vector<KeyedUpdate>& updates, bool sorted) {
  if (updates.empty()) return;
  if (tree_.getTreeDepth() != 16) {  // not OctoMap's standard tree: one update at a time
    for (const KeyedUpdate& u : updates) tree_.updateNode(u.key, u.log_odds);
    return;
  }
  if (!sorted)
    std::sort(updates.begin(), updates.end(),
              [](const KeyedUpdate& a, const KeyedUpdate& b) { return a.order < b.order; });
  const KeyedUpdate* begin = updates.data();
  if (!tree_.getRoot()) tree_.updateNode((begin++)->key, updates.front().log_odds);  // creates the root
  if (begin != updates.data() + updates.size())
    descend(tree_.getRoot(), 0, begin, updates.data() + updates.size(), false);
}

void RadarMap::descend(octomap::OcTreeNode* node, unsigned depth, const KeyedUpdate* begin, const KeyedUpdate* end,
                       bool created) {
  const float clamp_min = tree_.getClampingThresMinLog();
  if (depth == 16) {  // the voxel (keys are distinct: one update)
    if (!(node->getLogOdds() <= clamp_min && begin->log_odds <= 0.0f)) tree_.updateNodeLogOdds(node, begin->log_odds);
    return;
  }
  if (!created && !tree_.nodeHasChildren(node)) {
    // An existing leaf above the finest depth: a pruned block. Misses cannot lower it below
    // the clamp (updateNode's early abort); otherwise it is split as updateNode splits it.
    bool all_misses = true;
    for (const KeyedUpdate* u = begin; u != end && all_misses; ++u) all_misses = u->log_odds <= 0.0f;
    if (node->getLogOdds() <= clamp_min && all_misses) return;
    tree_.expandNode(node);
  }
  const unsigned shift = 3 * (15 - depth);
  for (const KeyedUpdate* first = begin; first != end;) {
    const unsigned child = static_cast<unsigned>((first->order >> shift) & 7u);
    const KeyedUpdate* last = first + 1;
    while (last != end && ((last->order >> shift) & 7u) == child) ++last;
    if (tree_.nodeChildExists(node, child))
      descend(tree_.getNodeChild(node, child), depth + 1, first, last, false);
    else  // a new child, as updateNode creates it (log-odds 0), and only the children it needs
      descend(tree_.createNodeChild(node, child), depth + 1, first, last, true);
    first = last;
  }
  if (!tree_.pruneNode(node)) node->updateOccupancyChildren();
}

}  // namespace omni
