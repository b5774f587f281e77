#pragma once
// Free space, the thesis's backward mapping (4.7.2) done forward: a range bin inside the field
// of view that holds no peak says there is no reflector at that range anywhere the sensor looks,
// so the voxels of its arc (2D) or of its shell part (3D) get a miss. The sample directions of
// every bin are built once (a stencil) and reused every scan: the cost per scan is bounded by the
// stencil's size, not by the map's.

#include <cstddef>
#include <optional>
#include <vector>

#include "cone_projection/sensor_window.hpp"
#include "cone_projection/voxel_key.hpp"
#include "doppler/range_line.hpp"

namespace omni {

enum class FreeSpaceShape {
  Arc2d,    // side2d / forward2d: the horizontal circle at range r through the radar, |azimuth| in FOV
  Shell3d,  // ring3d / two_sensor3d: the sphere of radius r inside the azimuth and elevation FOV
};

struct FreeSpaceStencil {
  FreeSpaceShape shape = FreeSpaceShape::Arc2d;
  double resolution_m = 0.0;
  double bin_m = 0.0;   // bin k lies at range k * bin_m (RangeLine)
  int first_bin = 0;    // first observed bin (ranges below min_range_m are muted)
  int n_bins = 0;       // bins first_bin .. n_bins - 1 have samples
  SensorWindow window;  // the field of view (Arc2d: only its azimuth limits are used)
  // Unit sample directions: in the sensor frame (Shell3d) or in the horizontal frame of the
  // boresight (Arc2d: x = the boresight projected onto the ground plane, z = up, z component 0).
  std::vector<Eigen::Vector3f> directions;
  std::vector<std::size_t> bin_begin;  // bin k's samples: [bin_begin[k - first_bin], bin_begin[k - first_bin + 1])

  double range_m(int bin) const { return bin * bin_m; }
};

// Stencil for bins 0 .. n_bins - 1 of width bin_m: every bin at or beyond min_range_m gets
// directions spaced at most step_voxels * resolution_m apart on its arc or shell part (rows of
// constant elevation, then azimuth), edges included. Throws std::invalid_argument on a
// non-positive resolution, bin width or step, a negative n_bins, or an invalid FOV.
FreeSpaceStencil build_free_space_stencil(FreeSpaceShape shape, double resolution_m, double bin_m, int n_bins,
                                          double min_range_m, double fov_azimuth_deg, double fov_elevation_deg,
                                          double step_voxels);

// Per bin of a line with n_bins bins: true when a peak covers it, i.e. |k bin_m - range| <=
// fwhm / 2 + margin_m for some peak (such bins are not free).
std::vector<bool> occupied_bins(const std::vector<Peak>& peaks, int n_bins, double bin_m, double margin_m);

// Normal of the half-plane left (side = +1) or right (-1) of the horizontal velocity: side2d
// only frees the mounted side. Nullopt for side 0 or a vertical velocity.
std::optional<Vec3> side_half_plane_normal(const Vec3& v_dir_world, int side);

// The distinct voxels (sorted by key, each with `weight`) that the stencil's free bins hit for a
// radar at T_world_radar. A bin is free when it lies below occupied.size() and is not marked;
// bins beyond occupied.size() or the stencil are skipped. A voxel is emitted only when its
// centre c satisfies, with p the radar position and r the bin's range:
//   Shell3d: |c - p| <= r + resolution / 2 and the direction of c - p is in the window;
//   Arc2d:   the same for the horizontal part of c - p, azimuth about the horizontal boresight;
//   both:    (c - p) . keep_side_normal_world >= 0 when a normal is given.
// An Arc2d stencil for a radar whose boresight is vertical emits nothing.
std::vector<WeightedVoxel> free_space_misses(const FreeSpaceStencil& stencil, const Iso3& T_world_radar,
                                             const std::vector<bool>& occupied, double weight,
                                             const std::optional<Vec3>& keep_side_normal_world = std::nullopt);

// The same voxels unsorted and not deduplicated (a voxel may appear more than once, never twice
// in a row), into `keys` (cleared first): for a caller that sorts them its own way anyway
// (RadarMap::add_misses).
void free_space_candidates(const FreeSpaceStencil& stencil, const Iso3& T_world_radar,
                           const std::vector<bool>& occupied, const std::optional<Vec3>& keep_side_normal_world,
                           std::vector<VoxelKey>& keys);

// The free region of one 3D (Shell3d) scan as a solid: the points whose range from the radar lies
// in [r_a - resolution / 2, r_b + resolution / 2] for a run a..b of free bins (as in
// free_space_candidates, a bin is free when it lies below occupied.size() and the stencil's bins
// and is not marked) and whose direction lies in the stencil's window. What a Shell3d stencil
// samples every step_voxels, every point of it: for updating whole blocks of voxels at once
// (RadarMap::add_free_region).
class FreeShellRegion {
 public:
  enum class Part { Outside, Inside, Partial };
  // Throws std::invalid_argument unless the stencil is Shell3d.
  FreeShellRegion(const FreeSpaceStencil& stencil, const Iso3& T_world_radar, const std::vector<bool>& occupied);
  // Where the cube of points centre_world +- half_m (per axis; half_m >= 0, 0: one point) lies:
  // Inside only when every point of it is in the region, Outside only when none is, Partial
  // otherwise (also when unsure, within 1e-9 m or rad of a limit). For half_m = 0 the point test
  // itself: Inside or Outside.
  Part classify(const Vec3& centre_world, double half_m) const;
  // True when no bin is free (every cube is Outside).
  bool empty() const { return ranges_.empty(); }

 private:
  Vec3 p_world_;
  Eigen::Matrix3d R_radar_world_;
  SensorWindow window_;
  std::vector<std::pair<double, double>> ranges_;  // [r_min, r_max] per run of free bins, ascending
  // The window's limits as sines and cosines (classify compares without inverse trigonometry):
  // elevation limits, the azimuth range's middle and the cosine of its half width.
  double sin_el_min_, sin_el_max_, cos_az_mid_, sin_az_mid_, cos_az_half_;
};

}  // namespace omni
