#pragma once
// The least-squares round reflector of a set of sightings in D dimensions (2: the plane, 3:
// space): r_k = |c - x_k| - a, damped Gauss-Newton (Levenberg-Marquardt). Private to
// cone_projection (track_fusion.cpp, pair_fusion.cpp).

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace omni::detail {

// A direction of arrival seen from sighting x (planar fits only): the unit bearing b and its
// standard error (rad). The fit then also minimises the bearings' angular residuals, which fix
// the cross-range place of a reflector whose ranges cannot (one near the line of travel, where
// the range curve tells the reflector's distance from the path only to second order).
struct BearingSighting {
  Eigen::Vector2d x = Eigen::Vector2d::Zero();
  Eigen::Vector2d b = Eigen::Vector2d::UnitX();
  double sigma_rad = 0.0;
};

// The range error the bearings' residuals are weighed against (m): about the sub-bin peak's.
constexpr double kBearingFitRangeSigma_m = 1e-3;
// The largest mean squared bearing residual, in units of the bearings' own errors.
constexpr double kMaxBearingChi2 = 4.0;

template <int D>
struct RoundFit {
  Eigen::Matrix<double, D, 1> centre;
  double radius_m = 0.0;
  Eigen::Matrix<double, D, D> cov;  // of the centre (m^2): the residual RMS's, or the walk's (see below)
  double rms_m = 0.0;
  int n = 0;
  double cost = 0.0;           // the minimised sum of squared (weighted) residuals
  bool radius_failed = false;  // a point stands in for a radius fit that failed (point_fallback)
};

// Generalised least squares under the odometry's translation walk (`walk_per_sqrt_m` per
// sqrt(m) in the horizontal, isotropic): whitens, in place, the first x.size() rows of the
// columns of Z (range residuals, or a Jacobian's columns) whose errors are white (sigma0_m) plus
// the walk of their sightings' positions relative to the newest: row k moves by
// sensitivity_rows.row(k) . e_k, e_newest = 0, e_k = e_k+1 + N(0, w^2 |x_k+1 - x_k| I). A
// Kalman filter over the walk's state from the newest sighting back (O(n)): each row becomes its
// innovation over the innovation's standard deviation, times sigma0_m, so whitened rows are
// commensurate with white ones of error sigma0_m. With the rows' full error covariance C,
// Z'^T Z' = sigma0^2 Z^T C^-1 Z.
// step_m[k]: the path walked between rows k and k + 1 (n - 1 of them; a row seen at the same
// moment as the one before, from another radar on the same body, walks 0).
inline void whiten_walk(const std::vector<double>& step_m, const Eigen::MatrixXd& sensitivity_rows, double sigma0_m,
                        double walk_per_sqrt_m, Eigen::MatrixXd& Z) {
  const std::size_t n = step_m.size() + 1;
  if (!(walk_per_sqrt_m > 0.0) || static_cast<Eigen::Index>(n) > Z.rows()) return;
  const Eigen::Index q = Z.cols();
  Eigen::Matrix2d P = Eigen::Matrix2d::Zero();
  Eigen::MatrixXd state = Eigen::MatrixXd::Zero(2, q);
  const double r0 = sigma0_m * sigma0_m;
  for (std::size_t j = n; j-- > 0;) {
    const Eigen::Index k = static_cast<Eigen::Index>(j);
    if (j + 1 < n) P.diagonal().array() += walk_per_sqrt_m * walk_per_sqrt_m * step_m[j];
    const Eigen::Vector2d h = sensitivity_rows.row(k).transpose();
    const Eigen::Vector2d Ph = P * h;
    const double S = h.dot(Ph) + r0;
    const Eigen::Vector2d K = Ph / S;
    const Eigen::RowVectorXd innovation = Z.row(k) - h.transpose() * state;
    state += K * innovation;
    P -= K * Ph.transpose();
    Z.row(k) = innovation * (sigma0_m / std::sqrt(S));
  }
}

// The path between consecutive sightings x (the walk's steps along one radar's path).
template <int D>
std::vector<double> path_steps(const std::vector<Eigen::Matrix<double, D, 1>>& x) {
  std::vector<double> steps;
  for (std::size_t k = 1; k < x.size(); ++k) steps.push_back((x[k] - x[k - 1]).norm());
  return steps;
}

template <int D>
void whiten_walk(const std::vector<Eigen::Matrix<double, D, 1>>& x, const Eigen::MatrixXd& sensitivity_rows,
                 double sigma0_m, double walk_per_sqrt_m, Eigen::MatrixXd& Z) {
  if (x.empty()) return;
  whiten_walk(path_steps<D>(x), sensitivity_rows, sigma0_m, walk_per_sqrt_m, Z);
}

// nullopt when the sightings are fewer than D + 2, the fit does not converge or needs a radius
// above max_radius_m, its RMS residual exceeds max_rms_m, or its normal matrix is singular.
// A negative radius is refitted with a = 0 (a point reflector); so is a failed radius fit when
// `point_fallback` (always with bearings): for a caller that lets a wall's fit compete with the
// point's, since a wall's ranges, like a near-axis reflector's, run the radius off. With
// walk_per_sqrt_m > 0 (the odometry's translation walk) the range rows are weighed by their
// errors' covariance (whiten_walk, relative to the newest sighting; walk_steps_m the path between
// consecutive sightings, by default along x), and the centre's covariance is that of the
// generalised least squares, at least the 1 mm white range error's.
template <int D>
std::optional<RoundFit<D>> fit_round_reflector(const std::vector<Eigen::Matrix<double, D, 1>>& x,
                                               const std::vector<double>& r, const Eigen::Matrix<double, D, 1>& initial,
                                               double max_radius_m, double max_rms_m,
                                               const std::vector<BearingSighting>& bearings = {},
                                               bool point_fallback = false, double walk_per_sqrt_m = 0.0,
                                               std::vector<double> walk_steps_m = {}) {
  static_assert(D == 2 || D == 3, "planar or spatial fits");
  using VecD = Eigen::Matrix<double, D, 1>;
  constexpr int kMaxIterations = 40;
  constexpr double kStepTolerance_m = 1e-7;
  constexpr double kRelativeCostTolerance = 1e-7;
  // The residual RMS the covariance is scaled by never falls below this (m): a handful of
  // sightings can fit by chance better than the ranges are known.
  constexpr double kMinRangeSigma_m = 5e-4;
  const std::size_t n = x.size();
  if (n < static_cast<std::size_t>(D + 2) || r.size() != n) return std::nullopt;
  // Bearings enter planar fits only; each is one more residual row, in units of the range error.
  const std::size_t m = D == 2 ? bearings.size() : 0;
  if (walk_per_sqrt_m > 0.0 && walk_steps_m.size() + 1 != n) walk_steps_m = path_steps<D>(x);

  struct Solution {
    Eigen::Matrix<double, D + 1, 1> theta;
    double cost = 0.0;
    Eigen::MatrixXd normal;
    bool converged = false;
  };
  auto solve = [&](bool fit_radius) {
    const int p = fit_radius ? D + 1 : D;
    Eigen::MatrixXd J(static_cast<Eigen::Index>(n + m), p);
    Eigen::VectorXd e(static_cast<Eigen::Index>(n + m));
    // Under the odometry's walk the range rows are whitened (whiten_walk): [J e] of the ranges.
    Eigen::MatrixXd ranges(static_cast<Eigen::Index>(n), p + 1), towards(static_cast<Eigen::Index>(n), 2);
    auto evaluate = [&](const Eigen::Matrix<double, D + 1, 1>& t, bool jacobian) {
      double cost = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        const Eigen::Index i = static_cast<Eigen::Index>(k);
        const VecD d = t.template head<D>() - x[k];
        const double len = std::max(d.norm(), 1e-9);
        ranges.row(i).template head<D>() = (d / len).transpose();
        if (fit_radius) ranges(i, D) = -1.0;
        ranges(i, p) = len - t(D) - r[k];
        towards.row(i) = (d / len).template head<2>().transpose();
      }
      whiten_walk(walk_steps_m, towards, kBearingFitRangeSigma_m, walk_per_sqrt_m, ranges);
      for (std::size_t k = 0; k < n; ++k) {
        const Eigen::Index i = static_cast<Eigen::Index>(k);
        cost += ranges(i, p) * ranges(i, p);
        if (jacobian) {
          J.row(i) = ranges.row(i).head(p);
          e(i) = ranges(i, p);
        }
      }
      if constexpr (D == 2) {
        for (std::size_t k = 0; k < m; ++k) {
          const BearingSighting& o = bearings[k];
          const Eigen::Vector2d d = t.template head<2>() - o.x;
          const double len = std::max(d.norm(), 1e-9);
          // sin of the angle from the bearing to the centre, over the bearing's error, times the
          // range error: the row is commensurate with the range rows.
          const double scale = kBearingFitRangeSigma_m / std::max(o.sigma_rad, 1e-6);
          const double s = (o.b.x() * d.y() - o.b.y() * d.x()) / len;
          const double res = scale * s;
          cost += res * res;
          if (jacobian) {
            const Eigen::Index i = static_cast<Eigen::Index>(n + k);
            const Eigen::Vector2d b_perp(-o.b.y(), o.b.x());
            J.row(i).template head<2>() = (scale * (b_perp / len - s * d / (len * len))).transpose();
            if (fit_radius) J(i, 2) = 0.0;
            e(i) = res;
          }
        }
      }
      return cost;
    };
    Solution s;
    s.theta.template head<D>() = initial;
    s.theta(D) = 0.0;
    double lambda = 1e-3;
    double cost = evaluate(s.theta, true);
    for (int it = 0; it < kMaxIterations; ++it) {
      const Eigen::MatrixXd H = J.transpose() * J;
      const Eigen::VectorXd g = J.transpose() * e;
      Eigen::MatrixXd A = H;
      A.diagonal() += lambda * H.diagonal().cwiseMax(1e-12);
      const Eigen::VectorXd step = -A.ldlt().solve(g);
      if (!step.allFinite()) break;
      Eigen::Matrix<double, D + 1, 1> next = s.theta;
      next.head(p) += step;
      const double next_cost = evaluate(next, false);
      if (next_cost < cost) {
        const double cost_before = cost;
        s.theta = next;
        cost = evaluate(s.theta, true);
        lambda = std::max(lambda * 0.1, 1e-9);
        // Converged when the step is tiny or no longer lowers the cost noticeably (a reflector
        // near the line of travel leaves a long, flat valley across the path).
        if (step.norm() < kStepTolerance_m || cost_before - cost <= kRelativeCostTolerance * cost_before) {
          s.converged = true;
          break;
        }
      } else {
        lambda *= 10.0;
        if (lambda > 1e8) {  // no step lowers the cost: a minimum
          s.converged = true;
          break;
        }
      }
    }
    s.cost = cost;
    s.normal = J.transpose() * J;
    return s;
  };

  // A fit of centre and radius; when the radius cannot be told from the distance (a reflector
  // near the line of travel: its ranges are those of a point a little farther on) the radius
  // fit does not converge, runs off or leaves a singular normal matrix; then the sightings are
  // fitted as a point (a = 0), whose bearing from the track is the same.
  auto finish = [&](const Solution& s, bool fit_radius) -> std::optional<RoundFit<D>> {
    if (!s.converged || !s.theta.allFinite() || s.theta(D) > max_radius_m) return std::nullopt;
    const int p = fit_radius ? D + 1 : D;
    if (static_cast<int>(n) <= p) return std::nullopt;
    RoundFit<D> fit;
    fit.centre = s.theta.template head<D>();
    fit.radius_m = std::max(0.0, s.theta(D));
    fit.n = static_cast<int>(n);
    double range_cost = 0.0;  // the RMS gate judges the ranges alone
    Eigen::MatrixXd residuals(static_cast<Eigen::Index>(n), 1), towards(static_cast<Eigen::Index>(n), 2);
    for (std::size_t k = 0; k < n; ++k) {
      const VecD d = s.theta.template head<D>() - x[k];
      const double res = d.norm() - s.theta(D) - r[k];
      range_cost += res * res;
      residuals(static_cast<Eigen::Index>(k), 0) = res;
      towards.row(static_cast<Eigen::Index>(k)) = (d / std::max(d.norm(), 1e-9)).template head<2>().transpose();
    }
    fit.cost = s.cost;
    fit.rms_m = std::sqrt(range_cost / static_cast<double>(n));
    if (fit.rms_m > max_rms_m) return std::nullopt;
    // The bearings must agree with one reflector too: a wall's specular point slides along it,
    // and its bearings keep their direction instead of converging on a point. Their share of the
    // cost is what the (whitened) ranges leave of it.
    if (m > 0) {
      whiten_walk(walk_steps_m, towards, kBearingFitRangeSigma_m, walk_per_sqrt_m, residuals);
      const double chi2 = (s.cost - residuals.squaredNorm()) / (kBearingFitRangeSigma_m * kBearingFitRangeSigma_m);
      if (chi2 / static_cast<double>(m) > kMaxBearingChi2) return std::nullopt;
    }
    const double sigma =
        std::max(std::sqrt(s.cost / static_cast<double>(static_cast<int>(n + m) - p)), kMinRangeSigma_m);
    Eigen::FullPivLU<Eigen::MatrixXd> lu(s.normal);
    if (!lu.isInvertible()) return std::nullopt;
    const Eigen::MatrixXd normal_inverse = lu.inverse();
    // Without the walk the rows' error is the residuals' own; with it the whitened rows hold
    // the walk's share, known in metres, and the residuals can only widen it.
    const double scale = walk_per_sqrt_m > 0.0 ? std::max(sigma, kBearingFitRangeSigma_m) : sigma;
    fit.cov = scale * scale * normal_inverse.topLeftCorner(D, D);
    if (!fit.cov.allFinite()) return std::nullopt;
    return fit;
  };
  const Solution with_radius = solve(true);
  if (with_radius.theta(D) >= 0.0) {
    std::optional<RoundFit<D>> fit = finish(with_radius, true);
    if (fit) {
      // The radius earns its parameter only when it lowers the cost by more than Akaike's
      // criterion asks (n ln(cost_point / cost_round) > 2): a reflector whose aspect barely
      // changes along the track (near the line of travel, or seen briefly) has the ranges of a
      // point, and the radius fit then trades radius for distance along a flat valley that
      // carries the bearing off with it.
      std::optional<RoundFit<D>> point = finish(solve(false), false);
      const double rows = static_cast<double>(n + m);
      if (point && rows * std::log(std::max(point->cost, 1e-30) / std::max(fit->cost, 1e-30)) <= 2.0) return point;
      return fit;
    }
    // Without bearings (and no wall fit competing) a point fit would take a wall's ranges for
    // a point's: only a negative radius falls back to it then.
    if (m == 0 && !point_fallback) return fit;
  }
  std::optional<RoundFit<D>> point = finish(solve(false), false);
  if (point) point->radius_failed = with_radius.theta(D) >= 0.0;
  return point;
}

}  // namespace omni::detail
