#pragma once
// The live map shared between the mapping thread (the only writer while mapping) and the HTTP
// threads: a RadarMap behind a reader/writer lock. Readers copy a snapshot under the shared lock
// and export from the copy, so an export blocks mapping only for the copy.

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <utility>

#include "octo_server/radar_map.hpp"

namespace omni {

class LiveMap {
 public:
  // Takes the map to continue (empty, or resumed from a saved .ot). Throws std::invalid_argument
  // for nullptr.
  explicit LiveMap(std::unique_ptr<RadarMap> map);

  // Runs fn(RadarMap&) under the exclusive lock and counts a change.
  template <class Fn>
  decltype(auto) write(Fn&& fn) {
    std::unique_lock lock(mutex_);
    version_.fetch_add(1);
    return fn(*map_);
  }

  // Runs fn(const RadarMap&) under the shared lock; keep it short (no exports).
  template <class Fn>
  decltype(auto) read(Fn&& fn) const {
    std::shared_lock lock(mutex_);
    return fn(std::as_const(*map_));
  }

  // A deep copy of the map (tree, intensities, counters), taken under the shared lock. The time
  // the lock was held is kept for last_snapshot_ms().
  std::unique_ptr<RadarMap> snapshot() const;

  // The map itself, for code that runs while no other thread uses it (set-up, the final save).
  RadarMap& unguarded() { return *map_; }

  // Counts write() calls: a changed version means the map may have changed.
  unsigned long version() const { return version_.load(); }
  // Milliseconds the shared lock was held by the latest snapshot().
  double last_snapshot_ms() const { return last_snapshot_ms_.load(); }

 private:
  std::unique_ptr<RadarMap> map_;
  mutable std::shared_mutex mutex_;
  std::atomic<unsigned long> version_{0};
  mutable std::atomic<double> last_snapshot_ms_{0.0};
};

}  // namespace omni
