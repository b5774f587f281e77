#pragma once
// The occupancy map: an OctoMap OcTree fed with weighted log-odds evidence, plus the weighted
// mean echo intensity of every voxel that received a hit.

#include <octomap/OcTree.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "octo_server/map/options.hpp"
#include "radar_io/core/types.hpp"

namespace omni {

// Running weighted sum of the intensities that hit one voxel.
struct IntensityAcc {
  double weight_sum = 0.0;
  double weighted_intensity_sum = 0.0;
};

// Calls fn(key) for each finest-resolution key the leaf at `it` covers: one for a leaf at the tree's
// depth, 8^levels for a pruned leaf `levels` above it.
template <class Fn>
void for_each_finest_key(const octomap::OcTree& tree, const octomap::OcTree::leaf_iterator& it, Fn&& fn) {
  const octomap::OcTreeKey k0 = it.getIndexKey();
  const int n = 1 << (tree.getTreeDepth() - it.getDepth());
  for (int dz = 0; dz < n; ++dz)
    for (int dy = 0; dy < n; ++dy)
      for (int dx = 0; dx < n; ++dx)
        fn(octomap::OcTreeKey(static_cast<octomap::key_type>(k0[0] + dx), static_cast<octomap::key_type>(k0[1] + dy),
                              static_cast<octomap::key_type>(k0[2] + dz)));
}

class RadarMap {
 public:
  // Empty map with options' resolution, hit/miss probabilities, clamping and occupancy threshold.
  // Throws std::invalid_argument (naming the map.* key) for values OctoMap cannot use.
  explicit RadarMap(const MapOptions& options);

  // A map continuing `tree` (a saved .ot, see load_map_ot in octo_server/export/map_resume.hpp): its nodes and
  // log-odds as they are, the sensor model and thresholds from options. Intensities start empty
  // (.ot files do not hold them). Throws std::invalid_argument (naming map.resolution_m) when the
  // tree's resolution differs from options.resolution_m, or as the constructor above.
  RadarMap(const MapOptions& options, const octomap::OcTree& tree);

  // Adds weight * logodds(prob_hit) to the voxel holding p_world (OctoMap clamps) and
  // weight * intensity to its intensity mean. Ignored (counted in n_rejected) if weight is not
  // positive and finite, intensity is not finite or p_world lies outside the tree's range.
  void add_evidence(const Vec3& p_world, double weight, float intensity);
  // The same, and remembers view_world (the direction from the sensor to the reflector; any
  // length, zero or non-finite: nothing remembered) among the voxel's hit directions: up to
  // kMaxHitViews, a new one only when it is further than map.miss_view_cone_deg / 2 from all.
  void add_evidence(const Vec3& p_world, double weight, float intensity, const Vec3& view_world);

  // Remembers view_world as a hit direction of the voxel holding p_world without adding
  // evidence (a second sensor that saw the same reflector).
  void add_hit_view(const Vec3& p_world, const Vec3& view_world);

  // Adds weight * logodds(prob_miss) to the voxel holding p_world; same rejection rules.
  void add_miss(const Vec3& p_world, double weight);
  // The same for a miss looking along view_world (sensor -> voxel), unless the voxel holds hit
  // directions and none lies within map.miss_view_cone_deg of view_world: then the miss is not
  // applied (counted in n_misses_out_of_view). Returns true when applied.
  bool add_miss(const Vec3& p_world, double weight, const Vec3& view_world);

  // One observation's misses at once: the same tree, counts and return values as calling
  // add_miss(m.p_world, m.weight, m.p_world - sensor_world) once per distinct voxel (several
  // updates of one voxel count as its first one; points outside the tree as one rejection each),
  // but the tree is walked once for the batch in key order (octo_server/map/src/miss_batch.cpp):
  // each touched node is updated and pruned once, and a pruned free leaf already at the clamp is
  // not descended into. Returns the number applied; *out_of_view (optional) gets the number
  // not applied because of the view cones.
  struct MissUpdate {
    Vec3 p_world;
    double weight = 0.0;
  };
  std::size_t add_misses(const std::vector<MissUpdate>& misses, const Vec3& sensor_world,
                         std::size_t* out_of_view = nullptr);

  // A region of space for add_free_region: where a cube of voxel centres lies in it.
  class FreeRegion {
   public:
    enum class Part { Outside, Inside, Partial };
    virtual ~FreeRegion() = default;
    // Inside only when every point of the cube centre_world +- half_m (per axis; 0: one point)
    // is in the region, Outside only when none is; for half_m = 0 Inside or Outside.
    virtual Part classify(const Vec3& centre_world, double half_m) const = 0;
  };
  // One observation's misses over a whole region: weight * logodds(prob_miss) for every voxel
  // whose centre is in `region`, except the voxels of blocks of boundary_voxels^3 voxels (a power
  // of two <= 256; 1: none) that the region covers only partly, which are left alone. Applied to
  // whole blocks where it can be: a block of unknown voxels becomes one leaf, a free leaf (log-odds
  // <= 0) without hit directions takes the update as a whole, a leaf at the free clamp is skipped;
  // occupied leaves, leaves that may hold hit directions and the voxels of inner nodes are
  // updated voxel by voxel, each as add_miss(centre, weight, centre - sensor_world) updates it
  // (the view cones included). Returns the number of voxels updated (voxels already at the free
  // clamp are neither updated nor counted); *out_of_view (optional) gets the number not updated
  // because of the view cones. Throws std::invalid_argument for a
  // weight that is not positive and finite or a boundary_voxels that is not a power of two <= 256.
  std::size_t add_free_region(const FreeRegion& region, double weight, const Vec3& sensor_world, int boundary_voxels,
                              std::size_t* out_of_view = nullptr);

  // The tree. Updates merge only the nodes they touch (OctoMap's lossless pruning inside updateNode);
  // prune() merges the rest.
  const octomap::OcTree& tree() const { return tree_; }
  // Merges every node whose 8 children are identical leaves into one leaf, as octomap_server does
  // before it publishes or saves (lossless: every voxel keeps its log-odds, later updates split
  // leaves again as needed). Called on what is published, served and saved.
  void prune() { tree_.prune(); }
  const MapOptions& options() const { return options_; }

  // Weighted mean intensity of the max-depth voxel key; 0 when it never received a hit.
  double intensity_at(const octomap::OcTreeKey& key) const;

  // Accepted add_evidence + add_miss calls.
  std::size_t n_updates() const { return n_updates_; }
  // Rejected calls (bad weight or point out of the tree's range).
  std::size_t n_rejected() const { return n_rejected_; }
  // Misses not applied because they looked at a hit voxel from outside its view cones.
  std::size_t n_misses_out_of_view() const { return n_misses_out_of_view_; }
  // Hit directions remembered for the max-depth voxel key (unit vectors, world frame).
  std::vector<Eigen::Vector3f> hit_views(const octomap::OcTreeKey& key) const;

  static constexpr int kMaxHitViews = 4;
  // Directions a voxel was hit from (see add_evidence with view_world).
  struct HitViews {
    std::array<Eigen::Vector3f, kMaxHitViews> dir;
    int n = 0;
  };
  using HitViewMap = std::unordered_map<octomap::OcTreeKey, HitViews, octomap::OcTreeKey::KeyHash>;
  // Every voxel's hit directions (for saving them, octo_server/export/hit_views_file.hpp).
  const HitViewMap& all_hit_views() const { return views_; }
  // Replaces the hit directions of `key` (loading a saved map).
  void set_hit_views(const octomap::OcTreeKey& key, const HitViews& views) {
    views_[key] = views;
    mark_view(key);
  }

  // Forgets all evidence, intensities and counters; options stay.
  void clear();

  // octomap_server's clear_bbx: every known max-depth voxel whose centre lies in the box
  // [min_world, max_world] becomes free at the clamping minimum and loses its intensity (pruned
  // leaves straddling the box are split first). Returns the number of voxels cleared. Throws
  // std::invalid_argument unless min_world <= max_world component-wise and both are finite.
  std::size_t clear_box(const Vec3& min_world, const Vec3& max_world);

 private:
  // The tree's probabilities and clamps and the view-cone cosines, from options_.
  void configure_tree();
  // Key of p for an update of the given weight, or false (counted) if the update is rejected.
  bool accept(const Vec3& p, double weight, octomap::OcTreeKey& key);
  // accept() plus a finite intensity (counted as rejected otherwise).
  bool accept_hit(const Vec3& p, double weight, float intensity, octomap::OcTreeKey& key);
  // The hit's log-odds and its share of the voxel's intensity mean.
  void apply_hit(const octomap::OcTreeKey& key, double weight, float intensity);

  // OctoMap's OcTree with a root made on demand (add_free_region starts from the root).
  class Tree : public octomap::OcTree {
   public:
    explicit Tree(double resolution_m) : octomap::OcTree(resolution_m) {}
    explicit Tree(const octomap::OcTree& tree) : octomap::OcTree(tree) {}
    octomap::OcTreeNode* ensure_root() {
      if (!root) {
        root = new octomap::OcTreeNode();
        ++tree_size;
        size_changed = true;
      }
      return root;
    }
  };
  MapOptions options_;
  Tree tree_;
  std::unordered_map<octomap::OcTreeKey, IntensityAcc, octomap::OcTreeKey::KeyHash> intensity_;
  void remember_view(const octomap::OcTreeKey& key, const Vec3& view_world);
  // add_miss's view-cone test: true when a miss along view_world may lower the voxel.
  bool miss_in_view(const octomap::OcTreeKey& key, const Vec3& view_world) const;
  // A key with its update and its position along the tree's traversal order (miss_batch.cpp).
  struct KeyedUpdate {
    std::uint64_t order = 0;
    octomap::OcTreeKey key;
    float log_odds = 0.0f;
    std::uint32_t source = 0;  // index of the input it came from (24 bytes in all: the sort moves less)
  };
  void apply_batch(std::vector<KeyedUpdate>& updates, bool sorted);
  // Applies [begin, end) (all in node's subtree) below node at `depth`; created: node is new.
  void descend(octomap::OcTreeNode* node, unsigned depth, const KeyedUpdate* begin, const KeyedUpdate* end,
               bool created);
  std::vector<KeyedUpdate> batch_;  // reused
  // add_free_region's walk: a node (null: not there yet, made when something is applied in it).
  struct RegionWalk;
  struct PendingNode {
    PendingNode* parent;
    unsigned child;
    octomap::OcTreeNode* node;
  };
  octomap::OcTreeNode* materialise(PendingNode& p);
  bool walk_region(RegionWalk& w, PendingNode& p, unsigned depth, const std::array<unsigned, 3>& k0,
                   FreeRegion::Part part);
  // True when a block (depth, corner key k0) may hold voxels with hit directions.
  bool block_maybe_viewed(const std::array<unsigned, 3>& k0, unsigned depth) const;

  HitViewMap views_;
  // A superset of views_'s keys: one bit per hash of a key, set when a key gets views and only
  // cleared with the map, so a clear bit proves there are none. Most misses fall on voxels never
  // hit, and the bit spares them the hash-map lookup (RadarMap::miss_in_view).
  static constexpr std::size_t kViewBits = std::size_t{1} << 18;
  static std::size_t view_bit(const octomap::OcTreeKey& k) {
    return (k[0] * 73856093u ^ k[1] * 19349663u ^ k[2] * 83492791u) & (kViewBits - 1);
  }
  void mark_view(const octomap::OcTreeKey& k) {
    view_bits_[view_bit(k) / 64] |= std::uint64_t{1} << (view_bit(k) % 64);
    for (unsigned level = 1; level <= kViewBlockLevels; ++level) {
      const std::size_t b = block_view_bit(k[0] >> level, k[1] >> level, k[2] >> level);
      block_view_bits_[level - 1][b / 64] |= std::uint64_t{1} << (b % 64);
    }
  }
  // The same one level of blocks at a time: blocks 2^level voxels wide, level 1 .. kViewBlockLevels
  // (coarser blocks always count as possibly viewed).
  static constexpr unsigned kViewBlockLevels = 6;
  static constexpr std::size_t kViewBlockBits = std::size_t{1} << 16;
  static std::size_t block_view_bit(unsigned x, unsigned y, unsigned z) {
    return (x * 73856093u ^ y * 19349663u ^ z * 83492791u) & (kViewBlockBits - 1);
  }
  std::array<std::vector<std::uint64_t>, kViewBlockLevels> block_view_bits_ = [] {
    std::array<std::vector<std::uint64_t>, kViewBlockLevels> a;
    for (auto& v : a) v.assign(kViewBlockBits / 64, 0);
    return a;
  }();
  bool maybe_viewed(const octomap::OcTreeKey& k) const {
    return (view_bits_[view_bit(k) / 64] >> (view_bit(k) % 64)) & 1u;
  }
  std::vector<std::uint64_t> view_bits_ = std::vector<std::uint64_t>(kViewBits / 64, 0);
  double view_cos_ = -1.0;       // cos(miss_view_cone_deg)
  double view_merge_cos_ = 1.0;  // cos(miss_view_cone_deg / 2)
  std::size_t n_updates_ = 0;
  std::size_t n_rejected_ = 0;
  std::size_t n_misses_out_of_view_ = 0;
};

}  // namespace omni
