#pragma once
// The live map shared between the mapping thread (the only writer while mapping) and the HTTP
// threads: a RadarMap behind a reader/writer lock. Readers share one immutable snapshot per map
// version: the first reader after a change copies the map under the shared lock, every later
// reader of that version gets the same copy, so an export blocks mapping only for one copy.

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <utility>

#include "octo_server/map/radar_map.hpp"

namespace omni {

// An immutable copy of the live map and the version it was taken at.
struct MapSnapshot {
  std::shared_ptr<const RadarMap> map;
  unsigned long version = 0;
  double copy_ms = 0.0;  // shared lock held to make this copy; 0 when an existing copy was reused
};

// How often shared_snapshot() copied the map and how often it handed out an existing copy.
struct SnapshotCounts {
  long copies = 0;
  long reuses = 0;
};

class LiveMap {
 public:
  // Takes the map to continue (empty, or resumed from a saved .ot). Throws std::invalid_argument
  // for nullptr.
  explicit LiveMap(std::unique_ptr<RadarMap> map);

  // Runs fn(RadarMap&) under the exclusive lock and counts a change. Every change of the map
  // must go through here: the version is what tells snapshots apart.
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

  // The map as of the current version, shared and never modified: the cached copy while the
  // version is the one it was taken at, otherwise a new deep copy (tree, intensities, counters)
  // taken under the shared lock and pruned after it (RadarMap::prune), which then replaces the
  // cached one. Concurrent callers after a change wait for the one copy instead of making their
  // own. Thread-safe.
  MapSnapshot shared_snapshot() const;

  // The map itself, for code that runs while no other thread uses it (set-up, the final
  // comparison in tests). Changes made through it are not seen by a cached snapshot.
  RadarMap& unguarded() { return *map_; }

  // Counts write() calls: a changed version means the map may have changed.
  unsigned long version() const { return version_.load(); }
  // Milliseconds the shared lock was held by the latest copy shared_snapshot() made.
  double last_snapshot_ms() const { return last_snapshot_ms_.load(); }
  // Copies made and copies reused by shared_snapshot() so far.
  SnapshotCounts snapshot_counts() const;

 private:
  std::unique_ptr<RadarMap> map_;
  mutable std::shared_mutex mutex_;
  std::atomic<unsigned long> version_{0};
  mutable std::atomic<double> last_snapshot_ms_{0.0};
  // The cached snapshot; snapshot_mutex_ is taken before mutex_, never the other way round.
  mutable std::mutex snapshot_mutex_;
  mutable std::shared_ptr<const RadarMap> cached_;
  mutable unsigned long cached_version_ = 0;
  mutable std::atomic<long> copies_{0};
  mutable std::atomic<long> reuses_{0};
};

}  // namespace omni
