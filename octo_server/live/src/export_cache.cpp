#include "export_cache.hpp"

namespace omni {

std::shared_ptr<const std::string> ExportCache::body(const MapSnapshot& snapshot, MapFile file, const Make& make) {
  Entry& e = entries_[static_cast<std::size_t>(file)];
  std::lock_guard lock(e.mutex);
  if (e.bytes && e.version == snapshot.version) {
    reused_.fetch_add(1);
    return e.bytes;
  }
  e.bytes = std::make_shared<const std::string>(make(*snapshot.map));
  e.version = snapshot.version;
  made_.fetch_add(1);
  return e.bytes;
}

}  // namespace omni
