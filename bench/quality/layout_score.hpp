#pragma once
// The random-scene quality benchmark (issue 17 item 5): one seeded random layout
// (sim/random_layout.hpp) mapped by the real pipeline with the product's configuration for its
// geometry, scored by octo_eval against the simulator's truth; and the table over many layouts.
//
// Figures of one layout: the slice's F1, precision and recall (octo_server/eval/quality.hpp);
// object recall = found / seen objects (seen: holding truth cells in the observed region); side
// accuracy = of the mapped detections that can be told apart from their mirror image across the
// radar's path line (the mapped point more than kOnPathOffset_m off that line and within
// kAttributeGate_m of an object's surface, or its mirror image is), the fraction mapped nearer
// the true surface than the mirror point; position error = octo_eval's median over found objects.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "octo_server/map/slice.hpp"
#include "radar_io/core/ground_truth.hpp"
#include "sim/random_layout.hpp"

namespace omni::quality {

// The configuration each geometry is mapped with: config/<file> of the source tree.
std::string config_file_for(LayoutGeometry geometry);

struct LayoutScore {
  LayoutGeometry geometry = LayoutGeometry::Side;
  std::uint64_t seed = 0;
  double f1 = 0.0, precision = 0.0, recall = 0.0;
  int objects_seen = 0, objects_found = 0;
  long side_judged = 0, side_right = 0;   // mapped detections whose side could be judged / was right
  double position_error_median_m = -1.0;  // -1: no object found
  double resolution_m = 0.0;
  long mapped = 0;                  // detections mapped
  std::vector<std::string> missed;  // seen objects not found
  nlohmann::json report;            // the run's report (octo_server/run/report.hpp)
  SliceGrid slice;                  // the mapped 2D slice
  std::string detections_csv;       // every mapped detection: where, its fit, its distance to the truth
  GroundTruth truth;                // the simulator's
  double object_recall() const { return objects_seen > 0 ? double(objects_found) / objects_seen : 1.0; }
  // -1 when no detection could be judged (3D geometries, or nothing mapped off the path)
  double side_accuracy() const { return side_judged > 0 ? double(side_right) / side_judged : -1.0; }
};

// The odometry the layouts are mapped with: the layout's drift (translation and heading random
// walks, sim/odometry_drift.hpp), its heading walk alone (what a gyro-less wheel odometry's
// heading does, with exact distances), or exact.
enum class Odometry { Drift, HeadingDrift, Exact };

// Maps layout `seed` of `geometry` with config_dir/config_file_for(geometry) and `overrides`
// (KEY=VALUE as --set), the layout's true mounts as the configured ones, sim.seed = seed and
// `odometry`. Throws what load_config and the simulator throw.
LayoutScore score_layout(LayoutGeometry geometry, std::uint64_t seed, const std::string& config_dir,
                         const std::vector<std::string>& overrides = {}, Odometry odometry = Odometry::Drift);

// Mean and worst over the layouts of one geometry (worst: the minimum, for the position error
// the maximum); the position error's centre is the median of the layouts' medians; the side's
// mean and worst are over the layouts with judged detections (-1: none).
struct Summary {
  int layouts = 0;
  double f1_mean = 0, f1_worst = 0, recall_mean = 0, recall_worst = 0, precision_mean = 0, precision_worst = 0;
  double object_recall_mean = 0, object_recall_worst = 0, side_mean = 0, side_worst = 0;
  double position_error_median_m = -1, position_error_worst_m = -1;
};
Summary summarize(const std::vector<LayoutScore>& scores);

// A picture of the slice for a person to look at (binary PPM, 4 pixels per cell, +y up):
// occupied black, free white, unknown grey; the truth's seen surface red, the radar path blue.
std::string slice_picture_ppm(const LayoutScore& score);

// One table row: "geometry layouts F1 recall precision object_recall side position_error".
std::string table_header();
std::string table_row(LayoutGeometry geometry, const Summary& s);

}  // namespace omni::quality
