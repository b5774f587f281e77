#include "octo_server/radar_map.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace omni {

namespace {

// Throws std::invalid_argument naming the key unless lo < value < hi.
void require_open_range(const char* key, double value, double lo, double hi) {
  if (!(value > lo && value < hi)) {
    throw std::invalid_argument(std::string("map.") + key + " = " + std::to_string(value) +
                                " must lie in (" + std::to_string(lo) + ", " + std::to_string(hi) +
                                ")");
  }
}

const MapOptions& validated(const MapOptions& o) {
  require_open_range("resolution_m", o.resolution_m, 0.0, 1.0e3);
  require_open_range("prob_hit", o.prob_hit, 0.5, 1.0);
  require_open_range("prob_miss", o.prob_miss, 0.0, 0.5);
  require_open_range("clamp_min", o.clamp_min, 0.0, 1.0);
  require_open_range("clamp_max", o.clamp_max, o.clamp_min, 1.0);
  require_open_range("occupancy_thresh", o.occupancy_thresh, 0.0, 1.0);
  return o;
}

}  // namespace

RadarMap::RadarMap(const MapOptions& options)
    : options_(validated(options)), tree_(options.resolution_m) {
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

void RadarMap::add_evidence(const Vec3& p_world, double weight, float intensity) {
  octomap::OcTreeKey key;
  if (!std::isfinite(intensity)) {
    ++n_rejected_;
    return;
  }
  if (!accept(p_world, weight, key)) return;
  tree_.updateNode(key, static_cast<float>(weight * tree_.getProbHitLog()));
  IntensityAcc& acc = intensity_[key];
  acc.weight_sum += weight;
  acc.weighted_intensity_sum += weight * static_cast<double>(intensity);
}

void RadarMap::add_miss(const Vec3& p_world, double weight) {
  octomap::OcTreeKey key;
  if (!accept(p_world, weight, key)) return;
  tree_.updateNode(key, static_cast<float>(weight * tree_.getProbMissLog()));
}

double RadarMap::intensity_at(const octomap::OcTreeKey& key) const {
  const auto it = intensity_.find(key);
  if (it == intensity_.end() || it->second.weight_sum <= 0.0) return 0.0;
  return it->second.weighted_intensity_sum / it->second.weight_sum;
}

void RadarMap::clear() {
  tree_.clear();
  intensity_.clear();
  n_updates_ = 0;
  n_rejected_ = 0;
}

}  // namespace omni
