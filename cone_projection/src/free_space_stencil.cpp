// Building free-space stencils and marking the bins peaks occupy (free_space.hpp).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cone_projection/free_space.hpp"

namespace omni {
namespace {

// n + 1 evenly spaced values from lo to hi with spacing <= step (one value when lo == hi);
// a full circle (span 2 pi) omits the repeated end.
std::vector<double> spaced(double lo, double hi, double radius_m, double step_m, bool full_circle) {
  const double arc_m = (hi - lo) * radius_m;
  const int n = std::max(1, static_cast<int>(std::ceil(arc_m / step_m)));
  std::vector<double> out;
  const int count = full_circle ? n : n + 1;
  for (int i = 0; i < count; ++i) out.push_back(lo + (hi - lo) * i / n);
  return out;
}

}  // namespace

FreeSpaceStencil build_free_space_stencil(FreeSpaceShape shape, double resolution_m, double bin_m, int n_bins,
                                          double min_range_m, double fov_azimuth_deg, double fov_elevation_deg,
                                          double step_voxels) {
  if (!(resolution_m > 0.0)) throw std::invalid_argument("free-space stencil: resolution_m must be > 0");
  if (!(bin_m > 0.0)) throw std::invalid_argument("free-space stencil: bin_m must be > 0");
  if (n_bins < 0) throw std::invalid_argument("free-space stencil: n_bins must be >= 0");
  if (!(step_voxels > 0.0)) throw std::invalid_argument("free-space stencil: step_voxels must be > 0");
  FreeSpaceStencil s;
  s.shape = shape;
  s.resolution_m = resolution_m;
  s.bin_m = bin_m;
  s.window = fov_window(fov_azimuth_deg, fov_elevation_deg);
  s.first_bin = std::max(1, static_cast<int>(std::ceil(min_range_m / bin_m - 1e-9)));
  s.n_bins = std::max(s.first_bin, n_bins);
  const double step_m = step_voxels * resolution_m;
  const bool full = s.window.full_azimuth();
  s.bin_begin.push_back(0);
  for (int k = s.first_bin; k < s.n_bins; ++k) {
    const double r = s.range_m(k);
    if (shape == FreeSpaceShape::Arc2d) {
      for (const double az : spaced(s.window.az_min_rad, s.window.az_max_rad, r, step_m, full)) {
        s.directions.emplace_back(static_cast<float>(std::cos(az)), static_cast<float>(std::sin(az)), 0.0f);
      }
    } else {
      for (const double el : spaced(s.window.el_min_rad, s.window.el_max_rad, r, step_m, false)) {
        const double ce = std::cos(el), se = std::sin(el);
        for (const double az : spaced(s.window.az_min_rad, s.window.az_max_rad, r * ce, step_m, full)) {
          s.directions.emplace_back(static_cast<float>(ce * std::cos(az)), static_cast<float>(ce * std::sin(az)),
                                    static_cast<float>(se));
        }
      }
    }
    s.bin_begin.push_back(s.directions.size());
  }
  return s;
}

std::vector<bool> occupied_bins(const std::vector<Peak>& peaks, int n_bins, double bin_m, double margin_m) {
  std::vector<bool> out(static_cast<std::size_t>(std::max(0, n_bins)), false);
  for (const Peak& p : peaks) {
    const double half = 0.5 * p.fwhm_m + margin_m;
    const int lo = std::max(0, static_cast<int>(std::ceil((p.range_m - half) / bin_m)));
    const int hi = std::min(n_bins - 1, static_cast<int>(std::floor((p.range_m + half) / bin_m)));
    for (int k = lo; k <= hi; ++k) out[static_cast<std::size_t>(k)] = true;
  }
  return out;
}

std::optional<Vec3> side_half_plane_normal(const Vec3& v_dir_world, int side) {
  const Vec3 v(v_dir_world.x(), v_dir_world.y(), 0.0);
  if (side == 0 || v.norm() < 1e-9) return std::nullopt;
  return Vec3(Vec3::UnitZ().cross(v.normalized()) * static_cast<double>(side));
}

}  // namespace omni
