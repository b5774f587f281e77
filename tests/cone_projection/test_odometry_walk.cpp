// The odometry's random walk in the planar placements' errors: the track fits' covariances
// (round reflector and wall, track_fusion.hpp), a detection's own cross-range error (side2d.hpp,
// own_cross_range_sigma_m), and the spread of a roughly placed detection (bearing_spread.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "cone_projection/bearing_spread.hpp"
#include "cone_projection/side2d.hpp"
#include "cone_projection/track_fusion.hpp"
#include "cone_projection/track_side.hpp"
#include "support/cone_geometry_fixtures.hpp"
// White-box: the walk's whitening is private to cone_projection.
#include "../cone_projection/src/round_reflector_fit.hpp"

namespace omni {
namespace {

constexpr double kWalk = 0.005;  // m per sqrt(m): the random layouts' odometry

// A pass along +x in 2 cm steps from x = 0 to `length_m`; the odometry's positions walk in x and
// y by kWalk per sqrt(m). Returns the odometry's positions; `truth` gets the true ones.
std::vector<Vec2> walking_pass(double length_m, std::mt19937_64& rng, std::vector<Vec2>& truth) {
  std::normal_distribution<double> step(0.0, kWalk * std::sqrt(0.02));
  std::vector<Vec2> odometry;
  Vec2 walk = Vec2::Zero();
  truth.clear();
  for (double x = 0.0; x <= length_m + 1e-9; x += 0.02) {
    if (!truth.empty()) walk += Vec2(step(rng), step(rng));
    truth.emplace_back(x, 0.0);
    odometry.push_back(truth.back() + walk);
  }
  return odometry;
}

// A point reflector near the line of travel, fitted on 200 passes: each fit's centre error (in
// the odometry's frame as it stands at the newest sighting) and covariance.
struct PointFitError {
  Vec2 error;
  Eigen::Matrix2d cov;
};
std::vector<PointFitError> point_fit_errors(double walk_in_fit) {
  const Vec2 reflector(2.6, 0.15);
  ProjectionOptions options;
  options.track_fusion_walk_per_sqrt_m = walk_in_fit;
  std::vector<PointFitError> all;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> range_noise(0.0, 3e-4);
    std::vector<Vec2> truth;
    const std::vector<Vec2> odometry = walking_pass(1.6, rng, truth);
    std::vector<double> ranges;
    for (const Vec2& x : truth) ranges.push_back((reflector - x).norm() + range_noise(rng));
    const auto fit = fit_track_point(odometry, ranges, reflector + Vec2(0.0, 0.05), options);
    if (fit) all.push_back({fit->centre_xy - (reflector + (odometry.back() - truth.back())), fit->cov_xy});
  }
  EXPECT_GT(all.size(), 150u);
  return all;
}

// Median normalised squared error of the fitted centre (2 degrees of freedom: 1.39 when the
// covariance is right).
double point_fit_nees(double walk_in_fit) {
  std::vector<double> all;
  for (const PointFitError& f : point_fit_errors(walk_in_fit)) all.push_back(f.error.dot(f.cov.inverse() * f.error));
  if (all.empty()) return 1e9;
  std::sort(all.begin(), all.end());
  return all[all.size() / 2];
}

// RMS error of the fitted centre along and across the line of travel.
Vec2 point_fit_rms_error(double walk_in_fit) {
  const std::vector<PointFitError> all = point_fit_errors(walk_in_fit);
  Vec2 sum = Vec2::Zero();
  for (const PointFitError& f : all) sum += f.error.cwiseProduct(f.error);
  return (sum / static_cast<double>(std::max<std::size_t>(1, all.size()))).cwiseSqrt();
}

TEST(OdometryWalk, APointFitsCovarianceHoldsTheWalk) {
  // Measured: median 2.29 with the walk in the fit (generalised least squares; its tail is
  // heavier than a Gaussian's: the flat valley of a near-axis fit), 201 without (the residuals
  // barely see the walk).
  const double with = point_fit_nees(kWalk), without = point_fit_nees(0.0);
  std::printf("point fit median NEES: with the walk %.2f, without %.1f\n", with, without);
  EXPECT_GT(with, 0.5);
  EXPECT_LT(with, 2.5);
  EXPECT_GT(without, 20.0);
}

TEST(OdometryWalk, WhiteningIsTheWalksGeneralisedLeastSquares) {
  // whiten_walk against the rows' dense error covariance C: sigma0^2 on the diagonal plus the
  // walk, h_k . h_l w^2 (path from the later of k, l to the newest). Z'^T Z' = sigma0^2 Z^T C^-1 Z
  // for any Z, on a bent, uneven path with turning sensitivities.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const int n = 40;
  std::vector<Vec2> x;
  Eigen::MatrixXd h(n, 2), Z(n, 3);
  for (int k = 0; k < n; ++k) {
    x.push_back(k == 0 ? Vec2::Zero() : Vec2(x.back() + Vec2(0.02 + 0.01 * unit(rng), 0.005 * unit(rng))));
    const double a = 0.3 + 0.02 * k;
    h.row(k) << std::cos(a), std::sin(a);
    for (int c = 0; c < 3; ++c) Z(k, c) = unit(rng);
  }
  const double sigma0 = 1e-3, w = kWalk;
  std::vector<double> to_newest(n, 0.0);
  for (int k = n - 2; k >= 0; --k) to_newest[k] = to_newest[k + 1] + (x[k + 1] - x[k]).norm();
  Eigen::MatrixXd C(n, n);
  for (int k = 0; k < n; ++k)
    for (int l = 0; l < n; ++l)
      C(k, l) = (k == l ? sigma0 * sigma0 : 0.0) + w * w * h.row(k).dot(h.row(l)) * to_newest[std::max(k, l)];
  const Eigen::MatrixXd expected = sigma0 * sigma0 * Z.transpose() * C.ldlt().solve(Z);
  Eigen::MatrixXd W = Z;
  detail::whiten_walk<2>(x, h, sigma0, w, W);
  const Eigen::MatrixXd got = W.transpose() * W;
  EXPECT_LT((got - expected).norm(), 1e-9 * expected.norm()) << got << "\n" << expected;
  // Without the walk nothing changes.
  Eigen::MatrixXd same = Z;
  detail::whiten_walk<2>(x, h, sigma0, 0.0, same);
  EXPECT_EQ(same, Z);
}

TEST(OdometryWalk, APointFitWeighsItsRangesByTheWalk) {
  // Told the walk, the fit weighs the ranges by their errors' full covariance (generalised least
  // squares, whiten_walk): the walk bends the range curve that a near-axis reflector's distance
  // from the path shows only to second order, and an unweighted fit takes the bend for that
  // distance and its range for the reflector's. Measured on this pass (the reflector 2.6 m ahead,
  // 0.15 m off the path): along the path 12.4 cm -> 7.7 mm; across it 7.4 -> 8.1 cm, which
  // neither fit can tell from the ranges (the DOA bearings do, in TrackFusion).
  const Vec2 weighted = point_fit_rms_error(kWalk), unweighted = point_fit_rms_error(0.0);
  std::printf("point fit RMS error along / across the path: weighted %.4f / %.4f m, unweighted %.4f / %.4f m\n",
              weighted.x(), weighted.y(), unweighted.x(), unweighted.y());
  EXPECT_LT(weighted.x(), 0.2 * unweighted.x());
  EXPECT_LT(weighted.y(), 1.25 * unweighted.y());
}

double wall_fit_nees(double walk_in_fit, double* rms_error_rad = nullptr) {
  // A wall across the path ahead, its normal 20 deg off the line of travel.
  const double phi = 20.0 * M_PI / 180.0;
  const Vec2 normal(std::cos(phi), std::sin(phi));
  const double offset_m = 3.0;
  ProjectionOptions options;
  options.track_fusion_walk_per_sqrt_m = walk_in_fit;
  double sum = 0.0, squared = 0.0;
  int n = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    std::mt19937_64 rng(seed);
    std::vector<Vec2> truth;
    const std::vector<Vec2> odometry = walking_pass(1.2, rng, truth);
    std::vector<double> ranges;
    for (const Vec2& x : truth) ranges.push_back(offset_m - normal.dot(x));
    const auto fit = fit_track_wall(odometry, ranges, normal, options);
    if (!fit) continue;
    const double e = std::atan2(fit->normal_xy.y(), fit->normal_xy.x()) - phi;
    sum += e * e / (fit->normal_sigma_rad * fit->normal_sigma_rad);
    squared += e * e;
    ++n;
  }
  EXPECT_GT(n, 150);
  if (rms_error_rad) *rms_error_rad = std::sqrt(squared / std::max(1, n));
  return sum / std::max(1, n);
}

TEST(OdometryWalk, AWallFitsNormalErrorHoldsTheWalk) {
  // Mean normalised squared error of the normal's direction (1 when right); measured 1.03 with
  // the walk in the fit (generalised least squares), 119 without. The walk weighs the ranges
  // too: the normal's RMS error falls (measured 0.88 -> 0.80 deg).
  double with_rms = 0.0, without_rms = 0.0;
  const double with = wall_fit_nees(kWalk, &with_rms), without = wall_fit_nees(0.0, &without_rms);
  std::printf("wall fit NEES: with the walk %.2f, without %.1f; RMS normal error %.3f deg against %.3f deg\n", with,
              without, with_rms * 180.0 / M_PI, without_rms * 180.0 / M_PI);
  EXPECT_LT(with, 2.5);
  EXPECT_GT(without, 5.0);
  EXPECT_LT(with_rms, without_rms);
}

TEST(OdometryWalk, OwnCrossRangeErrorAddsTheOdometrysParts) {
  Detection d;
  d.range_m = 2.0;
  d.ratio = 0.5;  // alpha = 60 deg
  d.ratio_sigma = 0.01;
  EXPECT_DOUBLE_EQ(own_cross_range_sigma_m(d), cross_range_sigma_m(2.0, 0.5, 0.01));
  d.odometry_ratio_sigma = 0.008;
  d.direction_sigma_rad = 0.01;
  EXPECT_NEAR(own_cross_range_sigma_m(d), 2.0 * std::sqrt((0.01 * 0.01 + 0.008 * 0.008) / 0.75 + 0.01 * 0.01), 1e-12);
  d.ratio = 1.0;  // alpha = 0: the angle tells nothing across
  EXPECT_TRUE(std::isinf(own_cross_range_sigma_m(d)));
}

Detection ahead_detection(double range_m) {
  Detection d;
  d.p_world_radar = Vec3(0.0, 0.0, 0.2);
  d.v_dir_world = Vec3::UnitX();
  d.range_m = range_m;
  d.ratio = 0.99;
  return d;  // boresight +x (identity orientation)
}

TEST(SpreadAboutBearing, OneHitAlongTheRangeCircleWithinThreeSigma) {
  ProjectionOptions options;
  options.spread_max_arc_m = 0.6;
  const Detection d = ahead_detection(2.0);
  const Vec2 bearing = Vec2(std::cos(0.05), std::sin(0.05));
  const std::vector<WeightedPoint> p = spread_about_bearing(d, bearing, 0.06, 0, options);
  ASSERT_GE(p.size(), 30u);  // 36 cm of arc every 1 cm
  double total = 0.0, mean_angle = 0.0;
  for (const WeightedPoint& w : p) {
    const Vec2 rel = w.p_world.head<2>() - d.p_world_radar.head<2>();
    EXPECT_NEAR(rel.norm(), 2.0, 1e-9);
    EXPECT_LE(std::abs(std::atan2(rel.y(), rel.x()) - 0.05) * 2.0, 3.0 * 0.06 + 1e-9);
    total += w.weight;
    mean_angle += w.weight * std::atan2(rel.y(), rel.x());
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_NEAR(mean_angle, 0.05, 1e-3);  // centred on the bearing
  // On the right of the path only (side -1): the left part of the arc is cut, the rest still one hit.
  const std::vector<WeightedPoint> right = spread_about_bearing(d, bearing, 0.06, -1, options);
  ASSERT_FALSE(right.empty());
  double right_total = 0.0;
  for (const WeightedPoint& w : right) {
    EXPECT_LE(w.p_world.y(), 1e-12);
    right_total += w.weight;
  }
  EXPECT_NEAR(right_total, 1.0, 1e-12);
  EXPECT_LT(right.size(), p.size());
}

TEST(SpreadAboutBearing, NothingWhenTheArcIsTooLongOrSpreadingIsOff) {
  ProjectionOptions options;
  const Detection d = ahead_detection(2.0);
  EXPECT_TRUE(spread_about_bearing(d, Vec2::UnitX(), 0.05, 0, options).empty());  // spread_max_arc_m = 0
  options.spread_max_arc_m = 0.6;
  EXPECT_TRUE(spread_about_bearing(d, Vec2::UnitX(), 0.11, 0, options).empty());  // 66 cm > 60 cm
  EXPECT_TRUE(spread_about_bearing(d, Vec2::UnitX(), 0.0, 0, options).empty());
  // Behind the radar: outside the field of view.
  EXPECT_TRUE(spread_about_bearing(d, -Vec2::UnitX(), 0.05, 0, options).empty());
}

TEST(TrackFusion, ATracksSpreadsTellItsPlaceOnceNotOncePerDetection) {
  // A can abeam on the left, every fit beyond a (deliberately tiny) cross-range gate: each
  // detection is spread about the fit's bearing, the k-th with total weight 1 / k.
  ProjectionOptions options;
  options.max_cross_range_sigma_m = 1e-4;
  options.spread_max_arc_m = 1.0;
  TrackFusion fusion(options);
  const Vec2 can(0.3, 0.8);
  std::vector<Detection> track;
  for (double x = -0.6; x <= 0.6 + 1e-9; x += 0.02) {
    const Vec2 to = can - Vec2(x, 0.0);
    track.push_back(testing_geo::left_looking_detection(x, to.norm() - 0.033, to.x() / to.norm(), 0.02, 3));
  }
  const std::vector<FusedDetection> out = testing_geo::fuse_track(fusion, track, 1, 3);
  ASSERT_EQ(out.size(), track.size());
  int k = 0;
  for (const FusedDetection& f : out) {
    EXPECT_FALSE(f.p_world);
    if (f.spread.empty()) continue;
    ++k;
    double total = 0.0;
    for (const WeightedPoint& w : f.spread) total += w.weight;
    EXPECT_NEAR(total, 1.0 / k, 1e-9) << k;
  }
  EXPECT_GT(k, 40);
}

TEST(PlaceUndecided, ARoughFitIsSpreadOnBothSidesOrRejected) {
  // A reflector 5 cm beside the path 2 m ahead, its track undecided: a fit too rough for the gate
  // is spread about the bearings to it and to its mirror image, half a hit each.
  Detection d = ahead_detection(2.0);
  TrackPointFit fit;
  fit.centre_xy = Vec2(2.0, 0.05);
  fit.cov_xy = Eigen::Matrix2d::Identity() * 0.04 * 0.04;  // 4 cm
  ProjectionOptions options;                               // gate 5 cm: placed
  const UndecidedPlacement placed = place_undecided(d, fit, options);
  EXPECT_FALSE(placed.spread);
  EXPECT_EQ(placed.points.size(), 2u);
  options.max_cross_range_sigma_m = 0.02;  // beyond the gate, spreading off: rejected
  const UndecidedPlacement rejected = place_undecided(d, fit, options);
  EXPECT_TRUE(rejected.points.empty());
  EXPECT_EQ(rejected.reject, ProjectionReject::Uncertain);
  options.spread_max_arc_m = 0.6;
  const UndecidedPlacement spread = place_undecided(d, fit, options);
  EXPECT_TRUE(spread.spread);
  double left = 0.0, right = 0.0;
  for (const WeightedPoint& p : spread.points) (p.p_world.y() > 0.0 ? left : right) += p.weight;
  EXPECT_NEAR(left + right, 1.0, 1e-9);
  EXPECT_NEAR(left, right, 0.05);
}

}  // namespace
}  // namespace omni
