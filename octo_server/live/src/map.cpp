#include "octo_server/live/map.hpp"

#include <stdexcept>

namespace omni {

LiveMap::LiveMap(std::unique_ptr<RadarMap> map) : map_(std::move(map)) {
  if (!map_) throw std::invalid_argument("LiveMap: no map");
}

MapSnapshot LiveMap::shared_snapshot() const {
  std::shared_ptr<const RadarMap> replaced;  // freed after the cache lock is released
  std::lock_guard cache_lock(snapshot_mutex_);
  // write() bumps the version before it changes the map, so an equal version means the cached
  // copy still is the map.
  if (cached_ && cached_version_ == version_.load()) {
    reuses_.fetch_add(1);
    return {cached_, cached_version_, 0.0};
  }
  std::shared_lock lock(mutex_);
  const auto t0 = std::chrono::steady_clock::now();
  const unsigned long version = version_.load();  // no write() can run while the lock is held
  auto pruned = std::make_shared<RadarMap>(*map_);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  lock.unlock();
  pruned->prune();  // what is served, published and saved is pruned (outside the lock: mapping goes on)
  std::shared_ptr<const RadarMap> copy = std::move(pruned);
  last_snapshot_ms_.store(ms);
  replaced = std::exchange(cached_, copy);
  cached_version_ = version;
  copies_.fetch_add(1);
  return {std::move(copy), version, ms};
}

SnapshotCounts LiveMap::snapshot_counts() const {
  return {copies_.load(), reuses_.load()};
}

}  // namespace omni
