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

template <int D>
struct RoundFit {
  Eigen::Matrix<double, D, 1> centre;
  double radius_m = 0.0;
  Eigen::Matrix<double, D, D> cov;  // of the centre (m^2), scaled by the residual RMS
  double rms_m = 0.0;
  int n = 0;
};

// nullopt when the sightings are fewer than D + 2, the fit does not converge or needs a radius
// above max_radius_m, its RMS residual exceeds max_rms_m, or its normal matrix is singular.
// A negative radius is refitted with a = 0 (a point reflector).
template <int D>
std::optional<RoundFit<D>> fit_round_reflector(const std::vector<Eigen::Matrix<double, D, 1>>& x,
                                               const std::vector<double>& r, const Eigen::Matrix<double, D, 1>& initial,
                                               double max_radius_m, double max_rms_m) {
  using VecD = Eigen::Matrix<double, D, 1>;
  constexpr int kMaxIterations = 40;
  constexpr double kStepTolerance_m = 1e-7;
  // The residual RMS the covariance is scaled by never falls below this (m): a handful of
  // sightings can fit by chance better than the ranges are known.
  constexpr double kMinRangeSigma_m = 5e-4;
  const std::size_t n = x.size();
  if (n < static_cast<std::size_t>(D + 2) || r.size() != n) return std::nullopt;

  struct Solution {
    Eigen::Matrix<double, D + 1, 1> theta;
    double cost = 0.0;
    Eigen::MatrixXd normal;
    bool converged = false;
  };
  auto solve = [&](bool fit_radius) {
    const int p = fit_radius ? D + 1 : D;
    Eigen::MatrixXd J(static_cast<Eigen::Index>(n), p);
    Eigen::VectorXd e(static_cast<Eigen::Index>(n));
    auto evaluate = [&](const Eigen::Matrix<double, D + 1, 1>& t, bool jacobian) {
      double cost = 0.0;
      for (std::size_t k = 0; k < n; ++k) {
        const VecD d = t.template head<D>() - x[k];
        const double len = std::max(d.norm(), 1e-9);
        const double res = len - t(D) - r[k];
        cost += res * res;
        if (jacobian) {
          const Eigen::Index i = static_cast<Eigen::Index>(k);
          J.row(i).template head<D>() = (d / len).transpose();
          if (fit_radius) J(i, D) = -1.0;
          e(i) = res;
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
        s.theta = next;
        cost = evaluate(s.theta, true);
        lambda = std::max(lambda * 0.1, 1e-9);
        if (step.norm() < kStepTolerance_m) {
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

  Solution s = solve(true);
  bool fit_radius = true;
  if (s.theta(D) < 0.0) {
    s = solve(false);
    fit_radius = false;
  }
  if (!s.converged || !s.theta.allFinite() || s.theta(D) > max_radius_m) return std::nullopt;
  const int p = fit_radius ? D + 1 : D;
  if (static_cast<int>(n) <= p) return std::nullopt;
  RoundFit<D> fit;
  fit.centre = s.theta.template head<D>();
  fit.radius_m = std::max(0.0, s.theta(D));
  fit.n = static_cast<int>(n);
  fit.rms_m = std::sqrt(s.cost / static_cast<double>(n));
  if (fit.rms_m > max_rms_m) return std::nullopt;
  const double sigma = std::max(std::sqrt(s.cost / static_cast<double>(static_cast<int>(n) - p)), kMinRangeSigma_m);
  Eigen::FullPivLU<Eigen::MatrixXd> lu(s.normal);
  if (!lu.isInvertible()) return std::nullopt;
  fit.cov = sigma * sigma * lu.inverse().topLeftCorner(D, D);
  if (!fit.cov.allFinite()) return std::nullopt;
  return fit;
}

}  // namespace omni::detail
