#pragma once
// The JSON body of GET /status: source state, frame counters, queue, rates, latency percentiles
// (sweep arrival -> map updated), the link's packet counters, the pipeline's counts, the map
// and the saver.

#include <nlohmann/json.hpp>

#include "octo_server/live/map.hpp"
#include "octo_server/live/mapper.hpp"
#include "octo_server/live/saver.hpp"

namespace omni {

// What the status shows of the map itself (read under the map's shared lock).
struct MapFacts {
  double resolution_m = 0.0;
  std::size_t nodes = 0;          // OcTree nodes (inner and leaves)
  std::size_t updates = 0;        // accepted evidence updates since start or reset
  std::size_t rejected = 0;       // rejected updates
  unsigned long version = 0;      // LiveMap::version()
  double last_snapshot_ms = 0.0;  // shared lock held by the latest copy for an export
  SnapshotCounts snapshots;       // copies made and reused for exports and saves
  long bodies_made = 0;           // GET /map.* and /slice.* bodies serialized
  long bodies_reused = 0;         // ... and served again for an unchanged version
};

// {"source": {...}, "frames": {...}, "queue": {...}, "rates": {...}, "latency_ms": {...},
//  "link": {...} (live sources only), "pipeline": {...}, "map": {...}, "saves": {...},
//  "uptime_s"}; see README.md "Live server".
nlohmann::json live_status_json(const std::string& source, const MapperStatus& mapper, const SaverStatus& saver,
                                const MapFacts& map);

}  // namespace omni
