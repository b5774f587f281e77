#pragma once
// The occupancy map: an OctoMap OcTree fed with weighted log-odds evidence, plus the weighted
// mean echo intensity of every voxel that received a hit.

#include <octomap/OcTree.h>

#include <cstddef>
#include <unordered_map>

#include "octo_server/map_options.hpp"
#include "radar_io/types.hpp"

namespace omni {

// Running weighted sum of the intensities that hit one voxel.
struct IntensityAcc {
  double weight_sum = 0.0;
  double weighted_intensity_sum = 0.0;
};

class RadarMap {
 public:
  // Empty map with options' resolution, hit/miss probabilities, clamping and occupancy threshold.
  // Throws std::invalid_argument (naming the map.* key) for values OctoMap cannot use.
  explicit RadarMap(const MapOptions& options);

  // A map continuing `tree` (a saved .ot, see load_map_ot in map_resume.hpp): its nodes and
  // log-odds as they are, the sensor model and thresholds from options. Intensities start empty
  // (.ot files do not hold them). Throws std::invalid_argument (naming map.resolution_m) when the
  // tree's resolution differs from options.resolution_m, or as the constructor above.
  RadarMap(const MapOptions& options, const octomap::OcTree& tree);

  // Adds weight * logodds(prob_hit) to the voxel holding p_world (OctoMap clamps) and
  // weight * intensity to its intensity mean. Ignored (counted in n_rejected) if weight is not
  // positive and finite, intensity is not finite or p_world lies outside the tree's range.
  void add_evidence(const Vec3& p_world, double weight, float intensity);

  // Adds weight * logodds(prob_miss) to the voxel holding p_world; same rejection rules.
  void add_miss(const Vec3& p_world, double weight);

  // The live tree. Only leaves with 8 identical children are ever merged (OctoMap's own lossless
  // pruning inside updateNode); prune() is never called.
  const octomap::OcTree& tree() const { return tree_; }
  const MapOptions& options() const { return options_; }

  // Weighted mean intensity of the max-depth voxel key; 0 when it never received a hit.
  double intensity_at(const octomap::OcTreeKey& key) const;

  // Accepted add_evidence + add_miss calls.
  std::size_t n_updates() const { return n_updates_; }
  // Rejected calls (bad weight or point out of the tree's range).
  std::size_t n_rejected() const { return n_rejected_; }

  // Forgets all evidence, intensities and counters; options stay.
  void clear();

  // octomap_server's clear_bbx: every known max-depth voxel whose centre lies in the box
  // [min_world, max_world] becomes free at the clamping minimum and loses its intensity (pruned
  // leaves straddling the box are split first). Returns the number of voxels cleared. Throws
  // std::invalid_argument unless min_world <= max_world component-wise and both are finite.
  std::size_t clear_box(const Vec3& min_world, const Vec3& max_world);

 private:
  // Key of p for an update of the given weight, or false (counted) if the update is rejected.
  bool accept(const Vec3& p, double weight, octomap::OcTreeKey& key);

  MapOptions options_;
  octomap::OcTree tree_;
  std::unordered_map<octomap::OcTreeKey, IntensityAcc, octomap::OcTreeKey::KeyHash> intensity_;
  std::size_t n_updates_ = 0;
  std::size_t n_rejected_ = 0;
};

}  // namespace omni
