// Per-scan miss voxels from a free-space stencil (free_space.hpp).
#include <algorithm>
#include <cmath>

#include "cone_projection/free_space.hpp"

namespace omni {
namespace {

bool azimuth_ok(double az, const SensorWindow& w) {
  return w.full_azimuth() || (az >= w.az_min_rad && az <= w.az_max_rad);
}

// The window tests without atan2 where the answer is clear, with the answer of the atan2 tests
// (in_window, azimuth_ok) always: elevation by its sine z / |d| against the limits' sines,
// azimuth by the cosine of the angle to the window's middle against the cosine of its half
// width. Both are monotonic in the angle with slope at most 1, so a direction more than
// kUndecided from every limit in those terms is more than kUndecided rad from it, far beyond
// the rounding of either test; nearer, the atan2 test decides. The azimuth arc never crosses
// atan2's cut at +-pi (its limits lie within [-pi, pi]), so "within half the width of the
// middle" is the same set of directions.
class WindowTest {
 public:
  explicit WindowTest(const SensorWindow& w)
      : w_(w),
        sin_el_min_(std::sin(w.el_min_rad)),
        sin_el_max_(std::sin(w.el_max_rad)),
        cos_mid_(std::cos(0.5 * (w.az_min_rad + w.az_max_rad))),
        sin_mid_(std::sin(0.5 * (w.az_min_rad + w.az_max_rad))),
        cos_half_(std::cos(0.5 * (w.az_max_rad - w.az_min_rad))),
        fast_(w.az_min_rad <= w.az_max_rad && w.el_min_rad <= w.el_max_rad) {}

  // in_window(d, window).
  bool contains(const Vec3& d) const {
    const double n = d.norm();
    if (!fast_ || !(n > 0.0)) return in_window(d, w_);
    const double s = d.z() / n;
    if (s > sin_el_max_ + kUndecided || s < sin_el_min_ - kUndecided) return false;
    if (s > sin_el_max_ - kUndecided || s < sin_el_min_ + kUndecided) return in_window(d, w_);
    if (w_.full_azimuth()) return true;
    const int az = azimuth_side(d.x(), d.y());
    return az < 0 ? in_window(d, w_) : az == 1;
  }

  // azimuth_ok(atan2(y, x), window) for (x, y) != 0.
  bool azimuth_contains(double x, double y) const {
    if (w_.full_azimuth()) return true;
    const int az = fast_ ? azimuth_side(x, y) : -1;
    return az < 0 ? azimuth_ok(std::atan2(y, x), w_) : az == 1;
  }

 private:
  static constexpr double kUndecided = 1e-9;
  // 1: clearly inside the azimuth limits, 0: clearly outside, -1: near a limit (or x = y = 0).
  int azimuth_side(double x, double y) const {
    const double h = std::sqrt(x * x + y * y);  // not hypot: its care for overflow is slow, the margin covers its ulp
    if (!(h > 0.0)) return -1;
    const double c = (x * cos_mid_ + y * sin_mid_) / h;
    if (c > cos_half_ + kUndecided) return 1;
    if (c < cos_half_ - kUndecided) return 0;
    return -1;
  }

  SensorWindow w_;
  double sin_el_min_, sin_el_max_, cos_mid_, sin_mid_, cos_half_;
  bool fast_;
};

}  // namespace

void free_space_candidates(const FreeSpaceStencil& stencil, const Iso3& T_world_radar,
                           const std::vector<bool>& occupied, const std::optional<Vec3>& keep_side_normal_world,
                           std::vector<VoxelKey>& keys) {
  keys.clear();
  const Vec3 p = T_world_radar.translation();
  // Stencil frame -> world: the radar itself (Shell3d) or its boresight's heading (Arc2d).
  Eigen::Matrix3d R_world_stencil = T_world_radar.linear();
  if (stencil.shape == FreeSpaceShape::Arc2d) {
    const Vec3 b = T_world_radar.linear() * Vec3::UnitX();
    if (std::hypot(b.x(), b.y()) < 1e-9) return;
    R_world_stencil = Eigen::AngleAxisd(std::atan2(b.y(), b.x()), Vec3::UnitZ()).toRotationMatrix();
  }
  const Eigen::Matrix3d R_stencil_world = R_world_stencil.transpose();
  const double res = stencil.resolution_m;
  const int last_bin = std::min(stencil.n_bins, static_cast<int>(occupied.size()));
  const WindowTest window(stencil.window);

  for (int k = stencil.first_bin; k < last_bin; ++k) {
    if (occupied[static_cast<std::size_t>(k)]) continue;
    const double r = stencil.range_m(k);
    const double r_max = r + 0.5 * res;
    const std::size_t i0 = stencil.bin_begin[static_cast<std::size_t>(k - stencil.first_bin)];
    const std::size_t i1 = stencil.bin_begin[static_cast<std::size_t>(k - stencil.first_bin + 1)];
    VoxelKey last{};
    bool have_last = false;
    for (std::size_t i = i0; i < i1; ++i) {
      const Vec3 q = p + r * (R_world_stencil * stencil.directions[i].cast<double>());
      const VoxelKey key = voxel_key(q, res);
      if (have_last && key == last) continue;  // consecutive samples often share a voxel
      last = key;
      have_last = true;
      const Vec3 delta = voxel_centre(key, res) - p;
      if (keep_side_normal_world && delta.dot(*keep_side_normal_world) < 0.0) continue;
      const Vec3 local = R_stencil_world * delta;
      if (stencil.shape == FreeSpaceShape::Arc2d) {
        const double horizontal = local.head<2>().norm();
        if (horizontal > r_max || horizontal == 0.0) continue;
        if (!window.azimuth_contains(local.x(), local.y())) continue;
      } else {
        if (local.norm() > r_max || !window.contains(local)) continue;
      }
      keys.push_back(key);
    }
  }
}

std::vector<WeightedVoxel> free_space_misses(const FreeSpaceStencil& stencil, const Iso3& T_world_radar,
                                             const std::vector<bool>& occupied, double weight,
                                             const std::optional<Vec3>& keep_side_normal_world) {
  std::vector<VoxelKey> keys;
  free_space_candidates(stencil, T_world_radar, occupied, keep_side_normal_world, keys);
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<WeightedVoxel> out;
  out.reserve(keys.size());
  for (const VoxelKey& key : keys) out.push_back({key, weight});
  return out;
}

}  // namespace omni
