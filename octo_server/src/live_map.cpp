#include "octo_server/live_map.hpp"

#include <stdexcept>

namespace omni {

LiveMap::LiveMap(std::unique_ptr<RadarMap> map) : map_(std::move(map)) {
  if (!map_) throw std::invalid_argument("LiveMap: no map");
}

std::unique_ptr<RadarMap> LiveMap::snapshot() const {
  std::shared_lock lock(mutex_);
  const auto t0 = std::chrono::steady_clock::now();
  auto copy = std::make_unique<RadarMap>(*map_);
  last_snapshot_ms_.store(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  return copy;
}

}  // namespace omni
