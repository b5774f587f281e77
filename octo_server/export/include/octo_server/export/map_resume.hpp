#pragma once
// `--resume PREFIX.ot`: a saved full log-odds map read back to continue mapping on top of it.

#include <filesystem>
#include <memory>
#include <stdexcept>

#include "octo_server/map/options.hpp"
#include "octo_server/map/radar_map.hpp"

namespace omni {

// A map file that cannot be resumed; what() names the file and the reason (exit status 2).
class MapLoadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The map saved in `ot_path` (written by export_ot) with options' sensor model. Throws
// MapLoadError when the file is missing or unreadable, is not an OctoMap .ot file, holds another
// tree type than OcTree, or was saved with another resolution than options.resolution_m. The hit
// directions saved beside it (PREFIX_views.bin, octo_server/export/hit_views_file.hpp) are loaded when present; a
// damaged views file is a MapLoadError naming it and the byte offset.
std::unique_ptr<RadarMap> load_map_ot(const std::filesystem::path& ot_path, const MapOptions& options);

}  // namespace omni
