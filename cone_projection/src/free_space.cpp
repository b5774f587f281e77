// Per-scan miss voxels from a free-space stencil (free_space.hpp).
#include <algorithm>
#include <cmath>
#include <stdexcept>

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

namespace omni {

FreeShellRegion::FreeShellRegion(const FreeSpaceStencil& stencil, const Iso3& T_world_radar,
                                 const std::vector<bool>& occupied)
    : p_world_(T_world_radar.translation()),
      R_radar_world_(T_world_radar.linear().transpose()),
      window_(stencil.window),
      sin_el_min_(std::sin(window_.el_min_rad)),
      sin_el_max_(std::sin(window_.el_max_rad)),
      cos_az_mid_(std::cos(0.5 * (window_.az_min_rad + window_.az_max_rad))),
      sin_az_mid_(std::sin(0.5 * (window_.az_min_rad + window_.az_max_rad))),
      cos_az_half_(std::cos(0.5 * (window_.az_max_rad - window_.az_min_rad))) {
  if (stencil.shape != FreeSpaceShape::Shell3d) throw std::invalid_argument("FreeShellRegion: needs a Shell3d stencil");
  const double half_res = 0.5 * stencil.resolution_m;
  const int last_bin = std::min(stencil.n_bins, static_cast<int>(occupied.size()));
  for (int k = stencil.first_bin; k < last_bin;) {
    if (occupied[static_cast<std::size_t>(k)]) {
      ++k;
      continue;
    }
    int b = k;
    while (b + 1 < last_bin && !occupied[static_cast<std::size_t>(b + 1)]) ++b;
    ranges_.emplace_back(stencil.range_m(k) - half_res, stencil.range_m(b) + half_res);
    k = b + 1;
  }
}

FreeShellRegion::Part FreeShellRegion::classify(const Vec3& centre_world, double half_m) const {
  constexpr double kEps = 1e-9;
  if (ranges_.empty()) return Part::Outside;
  const Vec3 d = R_radar_world_ * (centre_world - p_world_);
  const double n = d.norm();
  const double rho = half_m * 1.7320508075688772;  // the cube's bounding sphere
  if (!(rho > 0.0)) {                              // one point: the exact test
    bool in_range = false;
    for (const auto& [lo, hi] : ranges_) in_range = in_range || (n >= lo && n <= hi);
    return in_range && n > 0.0 && in_window(d, window_) ? Part::Inside : Part::Outside;
  }
  bool inside = false, touches = false;
  for (const auto& [lo, hi] : ranges_) {
    inside = inside || (n - rho >= lo + kEps && n + rho <= hi - kEps);
    touches = touches || (n + rho >= lo - kEps && n - rho <= hi + kEps);
  }
  if (!touches) return Part::Outside;
  if (n <= rho + kEps) return Part::Partial;  // the radar itself is in or near the cube
  // Every point of the sphere lies within beta = asin(rho / n) of d's direction: its elevation
  // within beta of d's elevation e, its azimuth within asin(rho / h) of d's (h: d's horizontal
  // length, when larger). The tests compare sines and cosines of e -+ beta (both within
  // [-pi, pi]: a cosine >= 0 places the angle within +-pi / 2, where the sine is monotonic).
  const double h = std::sqrt(d.x() * d.x() + d.y() * d.y());
  const double s_e = d.z() / n, c_e = h / n, s_b = rho / n, c_b = std::sqrt(std::max(0.0, 1.0 - s_b * s_b));
  const double sin_lo = s_e * c_b - c_e * s_b, cos_lo = c_e * c_b + s_e * s_b;  // e - beta
  const double sin_hi = s_e * c_b + c_e * s_b, cos_hi = c_e * c_b - s_e * s_b;  // e + beta
  if ((cos_lo >= kEps && sin_lo > sin_el_max_ + kEps) || (cos_hi >= kEps && sin_hi < sin_el_min_ - kEps))
    return Part::Outside;
  const bool el_inside =
      cos_lo >= kEps && sin_lo >= sin_el_min_ + kEps && cos_hi >= kEps && sin_hi <= sin_el_max_ - kEps;
  bool az_inside = window_.full_azimuth();
  if (!az_inside) {
    if (h <= rho + kEps) return Part::Partial;
    // delta: the angle of d's azimuth from the window's middle (0 .. pi); the cube's azimuths lie
    // within gamma = asin(rho / h) <= pi / 2 of d's. Inside: delta + gamma <= half width (a
    // sine >= 0 places delta + gamma within [0, pi], where the cosine is monotonic); outside:
    // delta - gamma > half width (delta - gamma >= 0 by its sine).
    const double c_d = (d.x() * cos_az_mid_ + d.y() * sin_az_mid_) / h;
    const double s_d = std::abs(d.y() * cos_az_mid_ - d.x() * sin_az_mid_) / h;
    const double s_g = rho / h, c_g = std::sqrt(std::max(0.0, 1.0 - s_g * s_g));
    const double cos_far = c_d * c_g - s_d * s_g, sin_far = s_d * c_g + c_d * s_g;    // delta + gamma
    const double cos_near = c_d * c_g + s_d * s_g, sin_near = s_d * c_g - c_d * s_g;  // delta - gamma
    if (sin_near >= kEps && cos_near < cos_az_half_ - kEps) return Part::Outside;
    az_inside = sin_far >= kEps && cos_far >= cos_az_half_ + kEps;
  }
  return inside && el_inside && az_inside ? Part::Inside : Part::Partial;
}

}  // namespace omni
