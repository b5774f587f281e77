#pragma once
// Output files of a run (docs/data-formats.md#output-files-of-a-prefix): each written atomically
// (octo_server/export/atomic_file.hpp), and the seven of a prefix as one all-or-nothing save
// (octo_server/export/atomic_file_set.hpp).

#include <octomap/OcTree.h>

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "octo_server/map/options.hpp"
#include "octo_server/map/radar_map.hpp"
#include "octo_server/map/slice.hpp"

namespace omni {

// Grey values of the slice image (nav2 map_server trinary convention).
inline constexpr unsigned char kPgmOccupied = 0;
inline constexpr unsigned char kPgmFree = 254;
inline constexpr unsigned char kPgmUnknown = 205;

// Throws std::invalid_argument (naming map.slice_*_thresh) unless nav2's trinary loader, reading
// the slice with these thresholds, gives back exactly the exported cells: that needs
// free_thresh in (1/255, 50/255] (50/255 = 0.196 is how occupied unknown grey 205 reads) and
// occupied_thresh in [50/255, 1).
void check_slice_thresholds(const MapOptions& options);

// Throws std::invalid_argument for a grid without resolution or with cells not matching
// width * height.
void check_slice_grid(const SliceGrid& grid);

// OctoMap binary tree (.bt, octovis) via writeBinaryConst: the tree is neither pruned nor
// thresholded.
void export_bt(const octomap::OcTree& tree, const std::filesystem::path& path);

// Full log-odds tree (.ot), readable with octomap::AbstractOcTree::read.
void export_ot(const octomap::OcTree& tree, const std::filesystem::path& path);

// Binary PCD of the centres of all occupied max-depth voxels (pruned leaves expanded), fields
// x y z occupancy intensity (float): occupancy = node probability, intensity = the map's mean.
void export_pcd(const RadarMap& map, const std::filesystem::path& path);

// Binary PGM (P5, maxval 255; image row 0 = highest y; occupied 0, free 254, unknown 205) and its
// map_server YAML (image = the pgm's file name, resolution, origin [x, y, 0.0] of the lower-left
// corner, negate 0, occupied_thresh, free_thresh, mode trinary). An empty grid is written as one
// unknown pixel at the grid's origin. Calls check_slice_thresholds and check_slice_grid first.
void export_slice(const SliceGrid& grid, const std::filesystem::path& pgm_path, const std::filesystem::path& yaml_path,
                  const MapOptions& options);

// Pretty-printed JSON (2-space indent, trailing newline).
void export_report(const nlohmann::json& report, const std::filesystem::path& path);

// The exact bytes export_bt, export_ot, export_pcd and export_slice write, for serving over
// HTTP without touching the disk. `image_name` is the `image:` entry of the slice YAML.
std::string bt_bytes(const octomap::OcTree& tree);
std::string ot_bytes(const octomap::OcTree& tree);
std::string pcd_bytes(const RadarMap& map);
std::string slice_pgm_bytes(const SliceGrid& grid);
std::string slice_yaml_text(const SliceGrid& grid, const std::string& image_name, const MapOptions& options);

// One file of a save as the report lists it: its name in the prefix's folder, its size and its
// CRC-32 (zlib's, as Python's zlib.crc32 computes it).
struct SavedFile {
  std::string name;
  std::uintmax_t bytes = 0;
  std::uint32_t crc32 = 0;
};

// What identifies one save: a unique id, the live map's version (none for offline runs) and the
// files written before the report, in order.
struct SaveManifest {
  std::string id;
  std::optional<unsigned long> map_version;
  std::vector<SavedFile> files;
  // {"id", "map_version" (null when none), "files": [{"name", "bytes", "crc32"}, ...]}
  nlohmann::json to_json() const;
};

// A save id unique within this machine: UTC time to the millisecond, process id and a counter,
// e.g. "20250611T101500.123Z-4242-3".
std::string new_save_id();

// Writes PREFIX.bt, PREFIX.ot, PREFIX.pcd, PREFIX_views.bin (octo_server/export/hit_views_file.hpp),
// PREFIX_slice.pgm, PREFIX_slice.yaml and PREFIX_report.json as one save: all seven to temporary
// files first, then renamed into place, the report last. The report written is `report` (an
// object, or null for {}) plus "save": the manifest of the other six files, so a reader can check that the files it
// sees are one save. Checks the thresholds and the grid (std::invalid_argument) and the directory (ExportError) before
// the first file. On any failure no file of the set is replaced and no temporary file remains; the ExportError names
// the file that failed. Returns the manifest.
SaveManifest export_all(const RadarMap& map, const SliceGrid& grid, const MapOptions& options,
                        const std::string& prefix, const nlohmann::json& report,
                        std::optional<unsigned long> map_version = std::nullopt);

}  // namespace omni
