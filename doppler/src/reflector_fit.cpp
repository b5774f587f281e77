#include "doppler/reflector_fit.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace omni {

Vec2 locate_reflector(const std::vector<ReflectorSighting>& sightings) {
  if (sightings.empty()) throw std::invalid_argument("locate_reflector: no sightings");
  const auto strongest = std::max_element(sightings.begin(), sightings.end(),
                                          [](const auto& a, const auto& b) { return a.peak < b.peak; });
  Vec2 p = strongest->p_xy_world +
           strongest->range_m * Vec2(std::cos(strongest->boresight_rad), std::sin(strongest->boresight_rad));
  std::vector<const ReflectorSighting*> lobe;
  for (const ReflectorSighting& s : sightings)
    if (s.peak >= 0.5 * strongest->peak) lobe.push_back(&s);
  for (int it = 0; it < 20; ++it) {
    Eigen::Matrix2d JtJ = Eigen::Matrix2d::Zero();
    Vec2 Jtr = Vec2::Zero();
    for (const ReflectorSighting* s : lobe) {
      const Vec2 d = p - s->p_xy_world;
      const double n = d.norm();
      if (n < 1e-9) continue;
      const Vec2 g = d / n;
      JtJ += g * g.transpose();
      Jtr += g * (n - s->range_m);
    }
    // The ranges pin the reflector only along the lines of sight; the spread of the radar's
    // positions across them decides whether the other direction is observable.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(JtJ);
    if (eig.eigenvalues()(0) < 1e-3 * std::max(1e-12, eig.eigenvalues()(1))) break;
    const Vec2 step = JtJ.ldlt().solve(Jtr);
    p -= step;
    if (step.norm() < 1e-7) break;
  }
  return p;
}

}  // namespace omni
