#pragma once
// PREFIX.html: one self-contained file showing a finished run (the viewer with the map, the path,
// the truth outline and the run figures embedded) that opens from disk with no server.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "octo_server/map/radar_map.hpp"
#include "octo_server/map/slice.hpp"
#include "octo_server/viewer/pose_path.hpp"
#include "radar_io/core/ground_truth.hpp"

namespace omni {

struct StandaloneView {
  std::string title;                                  // shown in the page (the prefix's name)
  const RadarMap* map = nullptr;                      // the voxels
  const SliceGrid* slice = nullptr;                   // the slice
  const PosePath* path = nullptr;                     // may be null
  const GroundTruth* truth = nullptr;                 // may be null: outline of the scene's objects
  nlohmann::json summary = nlohmann::json::object();  // shown as the status panel (report excerpts)
  std::vector<std::filesystem::path> figures;         // PNG files to embed (missing ones skipped)
};

// The data object viewer_page() embeds: {"title", "slice": {"png_base64", "origin_x_m",
// "origin_y_m", "resolution_m", "width", "height"}, "voxels": {"base64", "count", "resolution_m"},
// "path", "truth": [objects] | null, "summary", "figures": [{"name", "png_base64"}]}.
// Throws std::invalid_argument without map or slice.
nlohmann::json standalone_data(const StandaloneView& view);

// The report's parts the status panel of PREFIX.html shows: source, error, interrupted, quality,
// map, timing, live (a live save's counters) and the frame counts; {} when report is no object.
nlohmann::json standalone_summary(const nlohmann::json& report);

// Writes viewer_page(standalone_data(view)) to path atomically (temp + rename); ExportError on failure.
void write_standalone_html(const StandaloneView& view, const std::filesystem::path& path);

// Standard base64 (RFC 4648, with padding).
std::string base64(const std::string& bytes);

}  // namespace omni
