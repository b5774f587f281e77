#include "octo_server/map/radar_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "octo_server/map/option_keys.hpp"

namespace omni {

namespace {

// `o` after checking it against the map's key table: the ranges and rules the configuration
// loader applies (octo_server/map/option_keys.hpp). Throws std::invalid_argument naming the key.
const MapOptions& validated(const MapOptions& o) {
  validate(o);
  return o;
}

}  // namespace

RadarMap::RadarMap(const MapOptions& options) : options_(validated(options)), tree_(options.resolution_m) {
  configure_tree();
}

void RadarMap::configure_tree() {
  view_cos_ = options_.miss_view_cone_deg >= 180.0 ? -2.0 : std::cos(options_.miss_view_cone_deg * M_PI / 180.0);
  view_merge_cos_ = std::cos(0.5 * options_.miss_view_cone_deg * M_PI / 180.0);
  tree_.setProbHit(options_.prob_hit);
  tree_.setProbMiss(options_.prob_miss);
  tree_.setClampingThresMin(options_.clamp_min);
  tree_.setClampingThresMax(options_.clamp_max);
  tree_.setOccupancyThres(options_.occupancy_thresh);
}

bool RadarMap::accept(const Vec3& p, double weight, octomap::OcTreeKey& key) {
  if (!(std::isfinite(weight) && weight > 0.0) || !p.allFinite() ||
      !tree_.coordToKeyChecked(p.x(), p.y(), p.z(), key)) {
    ++n_rejected_;
    return false;
  }
  ++n_updates_;
  return true;
}

bool RadarMap::accept_hit(const Vec3& p_world, double weight, float intensity, octomap::OcTreeKey& key) {
  if (!std::isfinite(intensity)) {
    ++n_rejected_;
    return false;
  }
  return accept(p_world, weight, key);
}

void RadarMap::apply_hit(const octomap::OcTreeKey& key, double weight, float intensity) {
  tree_.updateNode(key, static_cast<float>(weight * tree_.getProbHitLog()));
  IntensityAcc& acc = intensity_[key];
  acc.weight_sum += weight;
  acc.weighted_intensity_sum += weight * static_cast<double>(intensity);
}

void RadarMap::add_evidence(const Vec3& p_world, double weight, float intensity) {
  octomap::OcTreeKey key;
  if (accept_hit(p_world, weight, intensity, key)) apply_hit(key, weight, intensity);
}

void RadarMap::add_evidence(const Vec3& p_world, double weight, float intensity, const Vec3& view_world) {
  octomap::OcTreeKey key;
  if (!accept_hit(p_world, weight, intensity, key)) return;
  if (view_cos_ > -1.5 && !views_.contains(key)) {
    // The first hit of a voxel: misses it took before had no hit direction to be judged
    // against, so they are forgotten (back to the prior) rather than held against the hit.
    if (const octomap::OcTreeNode* node = tree_.search(key); node && node->getLogOdds() < 0.0f)
      tree_.setNodeValue(key, 0.0f);
  }
  apply_hit(key, weight, intensity);
  remember_view(key, view_world);
}

void RadarMap::add_hit_view(const Vec3& p_world, const Vec3& view_world) {
  octomap::OcTreeKey key;
  if (p_world.allFinite() && tree_.coordToKeyChecked(p_world.x(), p_world.y(), p_world.z(), key))
    remember_view(key, view_world);
}

void RadarMap::remember_view(const octomap::OcTreeKey& key, const Vec3& view_world) {
  const double norm = view_world.norm();
  if (view_cos_ < -1.5 || !(std::isfinite(norm) && norm > 0.0)) return;  // cone 180: not needed
  const Eigen::Vector3f d = (view_world / norm).cast<float>();
  HitViews& v = views_[key];
  mark_view(key);
  int nearest = 0;
  float best = -2.0f;
  for (int i = 0; i < v.n; ++i) {
    const float c = v.dir[i].dot(d);
    if (c >= view_merge_cos_) return;  // already seen from about here
    if (c > best) best = c, nearest = i;
  }
  // A new direction; when the set is full it replaces the nearest one, keeping the spread.
  v.dir[v.n < kMaxHitViews ? v.n++ : nearest] = d;
}

void RadarMap::add_miss(const Vec3& p_world, double weight) {
  octomap::OcTreeKey key;
  if (!accept(p_world, weight, key)) return;
  tree_.updateNode(key, static_cast<float>(weight * tree_.getProbMissLog()));
}

bool RadarMap::miss_in_view(const octomap::OcTreeKey& key, const Vec3& view_world) const {
  if (view_cos_ < -1.5 || views_.empty() || !maybe_viewed(key)) return true;
  const auto it = views_.find(key);
  if (it == views_.end()) return true;
  const double norm = view_world.norm();
  bool within = !(std::isfinite(norm) && norm > 0.0);  // no direction: the miss counts
  const Eigen::Vector3f d = within ? Eigen::Vector3f::Zero() : Eigen::Vector3f((view_world / norm).cast<float>());
  for (int i = 0; !within && i < it->second.n; ++i) within = it->second.dir[i].dot(d) >= view_cos_;
  return within;
}

bool RadarMap::add_miss(const Vec3& p_world, double weight, const Vec3& view_world) {
  octomap::OcTreeKey key;
  if (!accept(p_world, weight, key)) return false;
  if (!miss_in_view(key, view_world)) {
    --n_updates_;
    ++n_misses_out_of_view_;
    return false;
  }
  tree_.updateNode(key, static_cast<float>(weight * tree_.getProbMissLog()));
  return true;
}

std::vector<Eigen::Vector3f> RadarMap::hit_views(const octomap::OcTreeKey& key) const {
  const auto it = views_.find(key);
  if (it == views_.end()) return {};
  return {it->second.dir.begin(), it->second.dir.begin() + it->second.n};
}

double RadarMap::intensity_at(const octomap::OcTreeKey& key) const {
  const auto it = intensity_.find(key);
  if (it == intensity_.end() || it->second.weight_sum <= 0.0) return 0.0;
  return it->second.weighted_intensity_sum / it->second.weight_sum;
}

void RadarMap::clear() {
  tree_.clear();
  intensity_.clear();
  views_.clear();
  std::fill(view_bits_.begin(), view_bits_.end(), 0);
  for (auto& bits : block_view_bits_) std::fill(bits.begin(), bits.end(), 0);
  n_updates_ = 0;
  n_rejected_ = 0;
  n_misses_out_of_view_ = 0;
}

}  // namespace omni

namespace omni {

namespace {

// options, after checking that `tree` was built with their resolution.
const MapOptions& matching(const MapOptions& options, const octomap::OcTree& tree) {
  const double res = tree.getResolution();
  if (!(std::abs(res - options.resolution_m) <= 1e-6 * options.resolution_m)) {
    throw std::invalid_argument("map.resolution_m = " + std::to_string(options.resolution_m) +
                                " differs from the saved map's resolution " + std::to_string(res));
  }
  return validated(options);
}

}  // namespace

RadarMap::RadarMap(const MapOptions& options, const octomap::OcTree& tree)
    : options_(matching(options, tree)), tree_(tree) {
  configure_tree();
}

std::size_t RadarMap::clear_box(const Vec3& min_world, const Vec3& max_world) {
  if (!min_world.allFinite() || !max_world.allFinite() || (min_world.array() > max_world.array()).any()) {
    throw std::invalid_argument("clear_box: min must be <= max on every axis and both finite");
  }
  std::vector<octomap::OcTreeKey> keys;
  for (auto it = tree_.begin_leafs(); it != tree_.end_leafs(); ++it) {
    const double half = it.getSize() / 2.0;
    const Vec3 c(it.getX(), it.getY(), it.getZ());
    if (((c.array() + half) < min_world.array()).any() || ((c.array() - half) > max_world.array()).any()) continue;
    for_each_finest_key(tree_, it, [&](const octomap::OcTreeKey& k) {
      const Vec3 p(tree_.keyToCoord(k[0]), tree_.keyToCoord(k[1]), tree_.keyToCoord(k[2]));
      if ((p.array() >= min_world.array()).all() && (p.array() <= max_world.array()).all()) keys.push_back(k);
    });
  }
  const float free_log = tree_.getClampingThresMinLog();
  for (const octomap::OcTreeKey& k : keys) {
    tree_.setNodeValue(k, free_log);
    intensity_.erase(k);
    views_.erase(k);
  }
  return keys.size();
}

}  // namespace omni
