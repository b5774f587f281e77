// Exact voxel traversal of circular arcs (ring3d.hpp: arc_voxels).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cone_projection/ring3d.hpp"

namespace omni {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;

// Angles in [0, 2 pi) inside one of the intervals where the circle crosses a plane
// coord_k = m * resolution_m, any m. Coordinate k along the circle is centre_k + rho cos(phi - psi).
void plane_crossings(double centre_k, double e1_k, double e2_k, double radius, double resolution_m,
                     const std::vector<AngleInterval>& intervals, std::vector<double>& out) {
  const double rho = radius * std::hypot(e1_k, e2_k);
  if (rho < 1e-12) return;
  const double psi = std::atan2(e2_k, e1_k);
  const auto m_lo = static_cast<long>(std::ceil((centre_k - rho) / resolution_m));
  const auto m_hi = static_cast<long>(std::floor((centre_k + rho) / resolution_m));
  for (long m = m_lo; m <= m_hi; ++m) {
    const double q = std::clamp((static_cast<double>(m) * resolution_m - centre_k) / rho, -1.0, 1.0);
    const double delta = std::acos(q);
    for (const double phi : {psi + delta, psi - delta}) {
      double w = std::fmod(phi, kTwoPi);
      if (w < 0.0) w += kTwoPi;
      for (const AngleInterval& iv : intervals) {
        if (w > iv.begin_rad && w < iv.end_rad) {
          out.push_back(w);
          break;
        }
      }
    }
  }
}

}  // namespace

std::vector<WeightedVoxel> arc_voxels(const Circle3& circle, const std::vector<AngleInterval>& intervals,
                                      double resolution_m) {
  if (!(resolution_m > 0.0)) throw std::invalid_argument("arc_voxels: resolution_m must be > 0");
  std::vector<WeightedVoxel> pieces;
  double total = 0.0;
  if (circle.radius <= 0.0) {
    for (const AngleInterval& iv : intervals) total += iv.length();
    if (total > 0.0) pieces.push_back({voxel_key(circle.centre, resolution_m), 1.0});
    return pieces;
  }
  const auto [e1, e2] = circle_basis(circle.normal);
  std::vector<double> crossings;
  for (int k = 0; k < 3; ++k)
    plane_crossings(circle.centre[k], e1[k], e2[k], circle.radius, resolution_m, intervals, crossings);
  std::sort(crossings.begin(), crossings.end());

  std::vector<double> breaks;
  for (const AngleInterval& iv : intervals) {
    if (iv.length() <= 0.0) continue;
    breaks.assign({iv.begin_rad});
    const auto first = std::upper_bound(crossings.begin(), crossings.end(), iv.begin_rad);
    const auto last = std::lower_bound(first, crossings.end(), iv.end_rad);
    breaks.insert(breaks.end(), first, last);
    breaks.push_back(iv.end_rad);
    for (std::size_t i = 0; i + 1 < breaks.size(); ++i) {
      const double len = breaks[i + 1] - breaks[i];
      if (len <= 0.0) continue;
      // Between consecutive crossings the arc stays in one voxel: its midpoint names it.
      const Vec3 mid = circle.centre + circle.radius * (std::cos(0.5 * (breaks[i] + breaks[i + 1])) * e1 +
                                                        std::sin(0.5 * (breaks[i] + breaks[i + 1])) * e2);
      pieces.push_back({voxel_key(mid, resolution_m), len});
      total += len;
    }
  }
  if (total <= 0.0) return {};
  std::sort(pieces.begin(), pieces.end(), [](const WeightedVoxel& a, const WeightedVoxel& b) { return a.key < b.key; });
  std::vector<WeightedVoxel> out;
  for (const WeightedVoxel& p : pieces) {
    if (!out.empty() && out.back().key == p.key) {
      out.back().weight += p.weight / total;
    } else {
      out.push_back({p.key, p.weight / total});
    }
  }
  return out;
}

}  // namespace omni
