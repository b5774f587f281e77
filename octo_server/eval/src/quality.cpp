#include "octo_server/eval/quality.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "nearest_points.hpp"
#include "observed_region.hpp"

namespace omni {

namespace {

// Slack for "within N cells" tests: cell centres lie on a lattice, so lattice distances that
// equal a threshold exactly must not fail by a rounding error.
constexpr double kSlack_m = 1e-9;

// Occupied slice cells inside the observed region.
struct MappedCells {
  std::vector<Vec2> centres;
  std::vector<char> mask;  // per grid cell, index iy * width + ix

  bool has(const SliceGrid& g, long ix, long iy) const {
    if (ix < 0 || iy < 0 || ix >= g.width || iy >= g.height) return false;
    return mask[static_cast<std::size_t>(iy * g.width + ix)] != 0;
  }
};

// A lattice cell holding seen surface points, with the objects those points belong to.
struct TruthCell {
  long ix = 0, iy = 0;
  Vec2 centre = Vec2::Zero();
  std::vector<std::size_t> objects;
  bool recalled = false;
};

MappedCells find_mapped(const SliceGrid& g, const ObservedRegion& region) {
  MappedCells m;
  m.mask.assign(g.cells.size(), 0);
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      if (g.at(ix, iy) != SliceGrid::kOccupied || !region.contains(g.center(ix, iy))) continue;
      m.mask[static_cast<std::size_t>(iy) * static_cast<std::size_t>(g.width) + static_cast<std::size_t>(ix)] = 1;
      m.centres.push_back(g.center(ix, iy));
    }
  }
  return m;
}

// A point on a cell boundary (to rounding) goes to the upper cell, whatever the grid's origin:
// the same map must score the same however far its slice extends.
long lattice(double v, double origin, double res) {
  return static_cast<long>(std::floor((v - origin) / res + 1e-9));
}

std::size_t nearest_object(const GroundTruth& truth, const Vec2& p) {
  std::size_t best = 0;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < truth.objects.size(); ++i) {
    const double d = distance_to_surface_xy(truth.objects[i], p);
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  }
  return best;
}

std::vector<TruthCell> find_truth(const SliceGrid& g, const GroundTruth& truth, const ObservedRegion& region) {
  std::vector<TruthCell> cells;
  std::unordered_map<std::int64_t, long> index;  // lattice cell -> cells index, -1 = not observed
  for (const Vec2& p : truth.seen_surface_xy) {
    const long ix = lattice(p.x(), g.origin_x_m, g.resolution_m);
    const long iy = lattice(p.y(), g.origin_y_m, g.resolution_m);
    const auto [it, added] = index.try_emplace(pack_index(ix, iy), -1);
    if (added) {
      const Vec2 centre = g.center(static_cast<int>(ix), static_cast<int>(iy));
      if (!region.contains(centre)) continue;
      it->second = static_cast<long>(cells.size());
      cells.push_back({ix, iy, centre, {}, false});
    }
    if (it->second < 0 || truth.objects.empty()) continue;
    std::vector<std::size_t>& objs = cells[static_cast<std::size_t>(it->second)].objects;
    const std::size_t obj = nearest_object(truth, p);
    if (std::find(objs.begin(), objs.end(), obj) == objs.end()) objs.push_back(obj);
  }
  return cells;
}

// Mean over points of the distance to the nearest indexed point.
double mean_distance(const std::vector<Vec2>& from, const NearestPoints& to) {
  double sum = 0.0;
  for (const Vec2& p : from) sum += to.distance(p);
  return sum / static_cast<double>(from.size());
}

// Found / position error of a cylinder, bar or point from the mapped cells around its centre.
ObjectQuality compact_object(const TruthObject& o, const SliceGrid& g, const MappedCells& m) {
  ObjectQuality q{o.name, o.kind, false, -1.0, -1.0, 0};
  const double res = g.resolution_m;
  const double reach = o.radius_m + 3.0 * res + kSlack_m;
  Vec2 sum = Vec2::Zero();
  int n = 0;
  for (long iy = lattice(o.center_xy.y() - reach, g.origin_y_m, res);
       iy <= lattice(o.center_xy.y() + reach, g.origin_y_m, res); ++iy) {
    for (long ix = lattice(o.center_xy.x() - reach, g.origin_x_m, res);
         ix <= lattice(o.center_xy.x() + reach, g.origin_x_m, res); ++ix) {
      if (!m.has(g, ix, iy)) continue;
      const Vec2 c = g.center(static_cast<int>(ix), static_cast<int>(iy));
      const double d = (c - o.center_xy).norm();
      if (d <= o.radius_m + res + kSlack_m) q.found = true;
      if (d <= reach) {
        sum += c;
        ++n;
      }
    }
  }
  if (q.found) {
    const Vec2 centroid = sum / static_cast<double>(n);
    q.position_error_m = std::abs((centroid - o.center_xy).norm() - o.radius_m);
  }
  return q;
}

// Recall over the wall's truth cells, found, and mean surface distance of nearby mapped cells.
ObjectQuality wall_object(std::size_t index, const TruthObject& o, const SliceGrid& g, const MappedCells& m,
                          const std::vector<TruthCell>& truth) {
  ObjectQuality q{o.name, o.kind, false, -1.0, -1.0, 0};
  int n_seen = 0, n_recalled = 0;
  for (const TruthCell& t : truth) {
    if (std::find(t.objects.begin(), t.objects.end(), index) == t.objects.end()) continue;
    ++n_seen;
    if (t.recalled) ++n_recalled;
  }
  if (n_seen == 0) return q;
  q.wall_recall = static_cast<double>(n_recalled) / static_cast<double>(n_seen);
  q.found = q.wall_recall >= 0.5;
  double sum = 0.0;
  int n = 0;
  for (const Vec2& c : m.centres) {
    const double d = distance_to_surface_xy(o, c);
    if (d <= 3.0 * g.resolution_m + kSlack_m) {
      sum += d;
      ++n;
    }
  }
  if (q.found && n > 0) q.position_error_m = sum / static_cast<double>(n);
  return q;
}

}  // namespace

nlohmann::json Quality::to_json() const {
  nlohmann::json objs = nlohmann::json::array();
  for (const ObjectQuality& o : objects) {
    nlohmann::json j = {{"name", o.name},
                        {"kind", std::string(object_kind_name(o.kind))},
                        {"found", o.found},
                        {"position_error_m", o.position_error_m},
                        {"n_truth_cells", o.n_truth_cells}};
    if (o.kind == ObjectKind::Wall) j["wall_recall"] = o.wall_recall;
    objs.push_back(std::move(j));
  }
  return {{"precision", precision},
          {"recall", recall},
          {"f1", f1},
          {"chamfer_m", chamfer_m},
          {"position_error_median_m", position_error_median_m},
          {"n_mapped_cells", n_mapped_cells},
          {"n_truth_cells", n_truth_cells},
          {"objects", std::move(objs)}};
}

Quality evaluate_quality(const SliceGrid& grid, const GroundTruth& truth, double max_range_m, double fov_azimuth_deg) {
  if (!(grid.resolution_m > 0.0) || !(max_range_m > 0.0) || !(fov_azimuth_deg >= 0.0)) {
    throw std::invalid_argument(
        "evaluate_quality needs a slice resolution > 0, max_range_m > 0 and fov_azimuth_deg >= 0");
  }
  const double res = grid.resolution_m;
  const ObservedRegion region(truth.radar_path, max_range_m, fov_azimuth_deg);
  const MappedCells mapped = find_mapped(grid, region);
  std::vector<TruthCell> truth_cells = find_truth(grid, truth, region);

  Quality q;
  q.n_mapped_cells = static_cast<int>(mapped.centres.size());
  q.n_truth_cells = static_cast<int>(truth_cells.size());

  int true_positives = 0;
  for (const Vec2& c : mapped.centres) {
    const bool near = std::any_of(truth.objects.begin(), truth.objects.end(), [&](const TruthObject& o) {
      return distance_to_surface_xy(o, c) <= 1.5 * res + kSlack_m;
    });
    if (near) ++true_positives;
  }
  int recalled = 0;
  std::vector<Vec2> truth_centres;
  for (TruthCell& t : truth_cells) {
    for (long dy = -1; dy <= 1 && !t.recalled; ++dy) {
      for (long dx = -1; dx <= 1 && !t.recalled; ++dx) {
        t.recalled = mapped.has(grid, t.ix + dx, t.iy + dy);
      }
    }
    if (t.recalled) ++recalled;
    truth_centres.push_back(t.centre);
  }
  if (q.n_mapped_cells > 0) q.precision = true_positives / static_cast<double>(q.n_mapped_cells);
  if (q.n_truth_cells > 0) q.recall = recalled / static_cast<double>(q.n_truth_cells);
  if (q.precision + q.recall > 0.0) {
    q.f1 = 2.0 * q.precision * q.recall / (q.precision + q.recall);
  }
  if (!mapped.centres.empty() && !truth_centres.empty()) {
    const NearestPoints truth_index(truth_centres, 4.0 * res);
    const NearestPoints mapped_index(mapped.centres, 4.0 * res);
    q.chamfer_m = 0.5 * (mean_distance(mapped.centres, truth_index) + mean_distance(truth_centres, mapped_index));
  }
  for (std::size_t i = 0; i < truth.objects.size(); ++i) {
    const TruthObject& o = truth.objects[i];
    q.objects.push_back(o.kind == ObjectKind::Wall ? wall_object(i, o, grid, mapped, truth_cells)
                                                   : compact_object(o, grid, mapped));
    q.objects.back().n_truth_cells =
        static_cast<int>(std::count_if(truth_cells.begin(), truth_cells.end(), [i](const TruthCell& t) {
          return std::find(t.objects.begin(), t.objects.end(), i) != t.objects.end();
        }));
  }
  std::vector<double> errors;
  for (const ObjectQuality& o : q.objects)
    if (o.found && o.position_error_m >= 0.0) errors.push_back(o.position_error_m);
  if (!errors.empty()) {
    std::sort(errors.begin(), errors.end());
    const std::size_t n = errors.size();
    q.position_error_median_m = n % 2 ? errors[n / 2] : 0.5 * (errors[n / 2 - 1] + errors[n / 2]);
  }
  return q;
}

}  // namespace omni
