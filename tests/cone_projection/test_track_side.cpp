// forward2d side decisions per track (track_side.hpp): near the line of travel a detection's own
// mirror candidates coincide, and the track's fit of its reflector (ranges and DOA bearings)
// gives the candidates that the DOA then decides between; a reflector on the path line is placed
// on it, undecided.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cone_projection/side_choice.hpp"
#include "cone_projection/track_fusion.hpp"
#include "cone_projection/track_side.hpp"

namespace omni {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kCanRadius_m = 0.033;

// A forward radar (boresight +x) driving along +x at y = 0 from x = 0 to 2 m towards a can at
// `centre`: one detection per 2 cm; ratio noise 0.01 (clamped at 1, as the estimator does), range
// noise 0.5 mm, DOA noise 0.5 deg, all seeded.
std::vector<Detection> ahead_track(const Vec2& centre, unsigned seed = 3) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<Detection> out;
  for (double x = 0.0; x <= 2.0 + 1e-9; x += 0.02) {
    Detection d;
    d.p_world_radar = Vec3(x, 0.0, 0.2);
    d.v_dir_world = Vec3::UnitX();
    d.q_world_radar = Eigen::Quaterniond::Identity();
    const Vec2 to = centre - Vec2(x, 0.0);
    d.range_m = to.norm() - kCanRadius_m + 5e-4 * unit(rng);
    d.ratio = std::min(1.0, to.x() / to.norm() + 0.01 * unit(rng));
    d.ratio_sigma = 0.01;
    d.doa_theta_rad = std::atan2(to.y(), to.x()) + 0.5 * kDeg * unit(rng);
    d.doa_coherence = 0.999;
    d.snr_db = 20.0;
    d.track_id = 4;
    out.push_back(d);
  }
  return out;
}

// How far from the can's surface the detections land when each is placed at its range on the
// bearing to the fitted centre (a short track cannot tell the radius from the distance: the
// centre slides along the line of sight, the bearing stays).
double worst_surface_error_m(const std::vector<Detection>& track, const Vec2& fitted, const Vec2& can) {
  double worst = 0.0;
  for (const Detection& d : track) {
    const Vec2 x = d.p_world_radar.head<2>();
    const Vec2 p = x + d.range_m * (fitted - x).normalized();
    worst = std::max(worst, std::abs((p - can).norm() - kCanRadius_m));
  }
  return worst;
}

SideEvidenceModel model() {
  return SideEvidenceModel{};
}

TEST(TrackSideVote, ANearAxisTrackDecidesItsSideByTheFittedReflector) {
  ProjectionOptions opt;
  for (const double y : {-0.15, 0.15}) {
    const Vec2 can(3.0, y);
    const std::vector<Detection> track = ahead_track(can);
    TrackSideVote vote(opt, model());
    for (const Detection& d : track) vote.add(d);
    ASSERT_TRUE(vote.fit()) << y;
    EXPECT_LT(worst_surface_error_m(track, vote.fit()->centre_xy, can), 0.01) << y;
    if (y > 0)
      EXPECT_GE(vote.llr(), opt.side_decision_llr);
    else
      EXPECT_LE(vote.llr(), -opt.side_decision_llr);
  }
}

TEST(TrackSideVote, OwnCandidatesAloneDoNotDecideAReflectorStraightAhead) {
  // 1.5 cm off the path line: 0.3-0.9 deg from the travel direction, where the ratio is clamped
  // at 1 for most detections. Neither the own candidates nor the fit can tell the side.
  ProjectionOptions opt;
  const Vec2 can(3.0, 0.015);
  const std::vector<Detection> track = ahead_track(can);
  TrackSideVote vote(opt, model());
  double own = 0.0;
  for (const Detection& d : track) {
    vote.add(d);
    own += side_log_likelihood_ratio(d, model());
  }
  EXPECT_LT(std::abs(own), opt.side_decision_llr);
  EXPECT_LT(std::abs(vote.llr()), opt.side_decision_llr);
  ASSERT_TRUE(vote.fit());
  // Undecided, each detection is placed on the path line's obstacle: within 1.5 cm of the can's
  // surface (both mirror images), one hit in all.
  for (const Detection& d : track) {
    const UndecidedPlacement placed = place_undecided(d, *vote.fit(), opt);
    ASSERT_EQ(placed.reject, ProjectionReject::None);
    ASSERT_FALSE(placed.points.empty());
    double total = 0.0;
    for (const WeightedPoint& p : placed.points) {
      EXPECT_LT(std::abs((p.p_world.head<2>() - can).norm() - kCanRadius_m), 0.015);
      total += p.weight;
    }
    EXPECT_NEAR(total, 1.0, 1e-12);
  }
}

TEST(PlaceUndecided, AReflectorFarFromThePathLineIsAmbiguous) {
  // 0.2 m off the path line its mirror image would be a ghost 0.4 m away: skipped.
  ProjectionOptions opt;
  TrackPointFit fit;
  fit.centre_xy = Vec2(3.0, 0.2);
  fit.cov_xy = 1e-6 * Eigen::Matrix2d::Identity();
  const Detection d = ahead_track(Vec2(3.0, 0.2)).front();
  EXPECT_EQ(place_undecided(d, fit, opt).reject, ProjectionReject::AmbiguousSide);
  fit.centre_xy = Vec2(3.0, 0.02);
  const UndecidedPlacement near = place_undecided(d, fit, opt);
  EXPECT_EQ(near.reject, ProjectionReject::None);
  ASSERT_EQ(near.points.size(), 2u);  // both mirror images, 4 cm apart
  EXPECT_NEAR(near.points[0].p_world.y(), -near.points[1].p_world.y(), 1e-9);
  fit.cov_xy = 1.0 * Eigen::Matrix2d::Identity();  // a fit that places nothing
  EXPECT_EQ(place_undecided(d, fit, opt).reject, ProjectionReject::Uncertain);
}

TEST(FitTrackPoint, BearingsPlaceAReflectorNearTheLineOfTravel) {
  ProjectionOptions opt;
  const Vec2 can(3.0, -0.12);
  const std::vector<Detection> track = ahead_track(can);
  std::vector<Vec2> x;
  std::vector<double> r;
  std::vector<DoaBearing> bearings;
  for (const Detection& d : track) {
    x.push_back(d.p_world_radar.head<2>());
    r.push_back(d.range_m);
    bearings.push_back(*doa_bearing(d, model()));
  }
  // From a start on the wrong side of the path: the bearings bring it across.
  const std::optional<TrackPointFit> fit = fit_track_point(x, r, Vec2(2.9, 0.1), opt, bearings);
  ASSERT_TRUE(fit);
  EXPECT_LT(worst_surface_error_m(track, fit->centre_xy, can), 0.01);
  EXPECT_LT(fit->centre_xy.y(), 0.0);
}

TEST(FitTrackPoint, BearingsOfAWallAreNotOnePoint) {
  // A wall across the path at 30 deg ahead: its specular point slides along it, its bearing keeps
  // the wall's normal, so no point reflector explains ranges and bearings together.
  ProjectionOptions opt;
  const Vec2 normal(std::cos(-60.0 * kDeg), std::sin(-60.0 * kDeg));  // from the path to the wall
  const double offset_m = 3.0;                                        // wall: p . normal = offset
  std::vector<Vec2> x;
  std::vector<double> r;
  std::vector<DoaBearing> bearings;
  for (double s = 0.0; s <= 2.0 + 1e-9; s += 0.02) {
    x.emplace_back(s, 0.0);
    r.push_back(offset_m - x.back().dot(normal));
    bearings.push_back({x.back(), normal, 2.0 * kDeg});
  }
  EXPECT_FALSE(fit_track_point(x, r, Vec2(1.5, -2.0), opt, bearings));
}

}  // namespace
}  // namespace omni
