#pragma once
// Map quality against the simulator's ground truth, on the 2D slice.
//
// Definitions (res = slice resolution; "cell" = a slice cell, judged by its centre):
// - observed region: cells within max_range_m of some pose of truth.radar_path and within
//   +-fov_azimuth_deg of that pose's boresight (+x of T_world_radar projected to xy). Everything
//   below only looks at mapped and truth cells inside it.
// - mapped cells: occupied slice cells in the observed region.
// - truth cells: cells of the slice's lattice (also beyond the slice's extent) holding a point
//   of truth.seen_surface_xy, in the observed region. Each seen point belongs to the object with
//   the smallest distance_to_surface_xy.
// - precision: fraction of mapped cells with distance_to_surface_xy <= 1.5 res to some object
//   (inside a cylinder counts as 0); 0 when there are no mapped cells.
// - recall: fraction of truth cells with a mapped cell in their 8-neighbourhood (or on
//   themselves); 0 when there are no truth cells. f1: harmonic mean, 0 if both are 0.
// - chamfer_m: mean of (mean distance from each mapped cell centre to the nearest truth cell
//   centre) and (mean distance from each truth cell centre to the nearest mapped cell centre);
//   -1 when either set is empty (never NaN).
// - objects (cylinder, bar, point): found = a mapped cell centre within radius + res of the
//   centre; position_error_m = | |centroid - centre| - radius | for the centroid of the mapped
//   cells within radius + 3 res of the centre, -1 when not found.
// - walls: wall_recall = recall over the truth cells of that wall (-1 without any);
//   found = wall_recall >= 0.5; position_error_m = mean distance_to_surface_xy of the mapped
//   cells within 3 res of the wall, -1 when not found.
// - every object: n_truth_cells = truth cells holding seen points of it (0: never seen in the
//   observed region, so it cannot be found; the quality benchmark's object recall skips it).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "octo_server/map/slice.hpp"
#include "radar_io/core/ground_truth.hpp"

namespace omni {

struct ObjectQuality {
  std::string name;
  ObjectKind kind = ObjectKind::Point;
  bool found = false;
  double position_error_m = -1.0;
  double wall_recall = -1.0;  // walls only
  int n_truth_cells = 0;      // truth cells of this object in the observed region
};

struct Quality {
  double precision = 0.0;
  double recall = 0.0;
  double f1 = 0.0;
  double chamfer_m = -1.0;
  double position_error_median_m = -1.0;  // median position error of the found objects (-1: none)
  int n_mapped_cells = 0;
  int n_truth_cells = 0;
  std::vector<ObjectQuality> objects;

  // {"precision", "recall", "f1", "chamfer_m", "position_error_median_m", "n_mapped_cells", "n_truth_cells",
  //  "objects": [{"name", "kind", "found", "position_error_m", "n_truth_cells"[, "wall_recall"]}]}
  nlohmann::json to_json() const;
};

// Evaluates grid against truth as defined above. Throws std::invalid_argument unless
// grid.resolution_m > 0, max_range_m > 0 and fov_azimuth_deg >= 0.
Quality evaluate_quality(const SliceGrid& grid, const GroundTruth& truth, double max_range_m, double fov_azimuth_deg);

}  // namespace omni
