// RadarMap::add_free_region: one observation's misses over a solid region, applied to whole
// blocks of the OcTree where the result is the same as one miss per voxel.
//
// The walk descends from the root into the blocks the region touches. A block wholly inside
// takes the update as one leaf when that is exact: unknown space (no node: a new leaf, as
// updateNode would make each of its voxels, log-odds 0 plus the miss) or a free leaf (log-odds
// <= 0) none of whose voxels has hit directions (every voxel the same value, the same update);
// a leaf at the free clamp is left as it is (updateNode's early abort). Everything else is
// updated voxel by voxel: an occupied leaf, a leaf that may hold hit directions and the
// children of inner nodes, down to the voxels, which take add_miss's view-cone test. So no
// occupied voxel is lowered by a block coarser than the voxel itself. Blocks of the boundary
// size that the region covers only partly are skipped, which bounds the walk's work near the
// region's surface. Touched inner nodes are recomputed and pruned once, after their children.
#include <stdexcept>

#include "octo_server/map/radar_map.hpp"

namespace omni {

struct RadarMap::RegionWalk {
  const FreeRegion& region;
  float log_odds;
  Vec3 sensor_world;
  unsigned finest_partial_depth;  // partly covered blocks at this depth or deeper are skipped
  double resolution_m;
  float clamp_min;
  std::size_t applied = 0, out_of_view = 0;
};

octomap::OcTreeNode* RadarMap::materialise(PendingNode& p) {
  if (!p.node) p.node = p.parent ? tree_.createNodeChild(materialise(*p.parent), p.child) : tree_.ensure_root();
  return p.node;
}

bool RadarMap::block_maybe_viewed(const std::array<unsigned, 3>& k0, unsigned depth) const {
  if (view_cos_ < -1.5 || views_.empty()) return false;
  const unsigned level = 16 - depth;
  if (level > kViewBlockLevels) return true;
  const std::size_t b = block_view_bit(k0[0] >> level, k0[1] >> level, k0[2] >> level);
  return (block_view_bits_[level - 1][b / 64] >> (b % 64)) & 1u;
}

bool RadarMap::walk_region(RegionWalk& w, PendingNode& p, unsigned depth, const std::array<unsigned, 3>& k0,
                           FreeRegion::Part part) {
  using Part = FreeRegion::Part;
  const std::size_t voxels = std::size_t{1} << (3 * (16 - depth));
  if (!p.node) {  // unknown space
    if (part == Part::Inside) {
      tree_.updateNodeLogOdds(materialise(p), w.log_odds);
      w.applied += voxels;
      return true;
    }
  } else if (!tree_.nodeHasChildren(p.node)) {  // a leaf: a voxel or a pruned block
    const float log_odds = p.node->getLogOdds();
    if (log_odds <= w.clamp_min) return false;
    if (depth == 16) {  // part is Inside: a point is never Partial
      const octomap::OcTreeKey key(static_cast<octomap::key_type>(k0[0]), static_cast<octomap::key_type>(k0[1]),
                                   static_cast<octomap::key_type>(k0[2]));
      const Vec3 centre(tree_.keyToCoord(key[0]), tree_.keyToCoord(key[1]), tree_.keyToCoord(key[2]));
      if (!miss_in_view(key, centre - w.sensor_world)) {
        ++w.out_of_view;
        return false;
      }
      tree_.updateNodeLogOdds(p.node, w.log_odds);
      ++w.applied;
      return true;
    }
    if (part == Part::Inside && log_odds <= 0.0f && !block_maybe_viewed(k0, depth)) {
      tree_.updateNodeLogOdds(p.node, w.log_odds);
      w.applied += voxels;
      return true;
    }
  }
  // The children, each classified first so that nothing is made or split for a child that
  // takes no update.
  const unsigned half = 1u << (15 - depth);
  const double half_m = 0.5 * (half - 1) * w.resolution_m;
  Part parts[8];
  std::array<unsigned, 3> keys[8];
  bool any = false;
  for (unsigned c = 0; c < 8; ++c) {
    keys[c] = {k0[0] + ((c & 1u) ? half : 0u), k0[1] + ((c & 2u) ? half : 0u), k0[2] + ((c & 4u) ? half : 0u)};
    if (part == Part::Inside) {
      parts[c] = Part::Inside;
    } else {
      const double off = 0.5 * static_cast<double>(half) - 32768.0;
      const Vec3 c_world((keys[c][0] + off) * w.resolution_m, (keys[c][1] + off) * w.resolution_m,
                         (keys[c][2] + off) * w.resolution_m);
      parts[c] = w.region.classify(c_world, half_m);
      if (parts[c] == Part::Partial && depth + 1 >= w.finest_partial_depth) parts[c] = Part::Outside;
    }
    any = any || parts[c] != Part::Outside;
  }
  if (!any) return false;
  const bool split = p.node && !tree_.nodeHasChildren(p.node);
  if (split) tree_.expandNode(p.node);  // a leaf partly covered, occupied or maybe viewed: its parts
  bool changed = false;
  for (unsigned c = 0; c < 8; ++c) {
    if (parts[c] == Part::Outside) continue;
    PendingNode child{&p, c, p.node && tree_.nodeChildExists(p.node, c) ? tree_.getNodeChild(p.node, c) : nullptr};
    changed = walk_region(w, child, depth + 1, keys[c], parts[c]) || changed;
  }
  if (!changed) {
    if (split) tree_.pruneNode(p.node);  // its children are still equal
    return false;
  }
  if (!tree_.pruneNode(p.node)) p.node->updateOccupancyChildren();
  return true;
}

std::size_t RadarMap::add_free_region(const FreeRegion& region, double weight, const Vec3& sensor_world,
                                      int boundary_voxels, std::size_t* out_of_view) {
  if (!(std::isfinite(weight) && weight > 0.0))
    throw std::invalid_argument("RadarMap::add_free_region: weight must be positive and finite");
  unsigned levels = 0;
  while (levels <= 8 && (1 << levels) < boundary_voxels) ++levels;
  if (boundary_voxels < 1 || levels > 8 || (1 << levels) != boundary_voxels)
    throw std::invalid_argument("RadarMap::add_free_region: boundary_voxels must be a power of two <= 256");
  if (out_of_view) *out_of_view = 0;
  if (tree_.getTreeDepth() != 16) throw std::logic_error("RadarMap::add_free_region: needs a 16-level tree");
  RegionWalk w{region,
               static_cast<float>(weight * tree_.getProbMissLog()),
               sensor_world,
               16 - levels,
               tree_.getResolution(),
               tree_.getClampingThresMinLog()};
  PendingNode root{nullptr, 0, tree_.getRoot()};
  // The root's block, the whole tree, centred on the origin.
  const FreeRegion::Part part = region.classify(Vec3::Zero(), 0.5 * (65536.0 - 1.0) * w.resolution_m);
  if (part != FreeRegion::Part::Outside) walk_region(w, root, 0, {0u, 0u, 0u}, part);
  n_updates_ += w.applied;
  n_misses_out_of_view_ += w.out_of_view;
  if (out_of_view) *out_of_view = w.out_of_view;
  return w.applied;
}

}  // namespace omni
