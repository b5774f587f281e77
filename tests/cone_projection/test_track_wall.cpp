// Walls in track fusion (track_fusion.hpp, fit_track_wall): a wall echoes from the foot of the
// perpendicular, so a track's ranges r_k = offset - n . x_k give its normal, and every detection
// of the track is placed along it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "cone_projection/track_fusion.hpp"
#include "support/cone_geometry_fixtures.hpp"

namespace omni {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A radar driving along +x at y = 0, looking left, seeing the wall n . p = offset (n towards
// the wall) at its foot point: one detection per 2 cm from x0 to x1, ranges with
// `range_noise_m` and Doppler ratios n . x-hat with `ratio_noise` (seeded).
std::vector<Detection> wall_track(const Vec2& n, double offset_m, double x0, double x1, double ratio_noise,
                                  double range_noise_m, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<Detection> out;
  for (double x = x0; x <= x1 + 1e-9; x += 0.02) {
    const double range_m = offset_m - n.dot(Vec2(x, 0.0)) + range_noise_m * unit(rng);
    const double ratio = n.x() + ratio_noise * unit(rng);
    out.push_back(testing_geo::left_looking_detection(x, range_m, ratio, std::max(ratio_noise, 1e-4), 3));
  }
  return out;
}

using testing_geo::fuse_track;
using testing_geo::positions;
using testing_geo::ranges;

const Vec2 kNormal(std::cos(60.0 * kDeg), std::sin(60.0 * kDeg));  // a wall 30 deg off the path, to the left

TEST(FitTrackWall, AStraightPassGivesTheNormalOnTheSideItStartsOn) {
  const std::vector<Detection> t = wall_track(kNormal, 1.5, -0.5, 0.5, 0.0, 0.0);
  ProjectionOptions opt;
  const auto left = fit_track_wall(positions(t), ranges(t), Vec2(0.0, 1.0), opt);
  ASSERT_TRUE(left);
  EXPECT_LT((left->normal_xy - kNormal).norm(), 1e-6);
  EXPECT_NEAR(left->offset_m, 1.5, 1e-6);
  EXPECT_LT(left->rms_m, 1e-6);
  EXPECT_EQ(left->n, static_cast<int>(t.size()));
  // Its mirror image across the path has the same ranges on a straight pass.
  const auto right = fit_track_wall(positions(t), ranges(t), Vec2(0.0, -1.0), opt);
  ASSERT_TRUE(right);
  EXPECT_LT((right->normal_xy - Vec2(kNormal.x(), -kNormal.y())).norm(), 1e-6);
}

TEST(FitTrackWall, TheNormalsErrorIsCoveredByItsSigma) {
  // 1 mm range noise over 1 m of travel, 40 seeds: the normal's direction error stays within 4 of
  // its own standard errors, and that error is far below a 2 cm window's (below 0.2 deg).
  ProjectionOptions opt;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const std::vector<Detection> t = wall_track(kNormal, 1.5, -0.5, 0.5, 0.0, 1e-3, seed);
    const auto fit = fit_track_wall(positions(t), ranges(t), Vec2(0.3, 1.0), opt);
    ASSERT_TRUE(fit) << seed;
    const double error = std::abs(std::atan2(fit->normal_xy.y(), fit->normal_xy.x()) - 60.0 * kDeg);
    EXPECT_LT(error, 4.0 * fit->normal_sigma_rad) << seed;
    EXPECT_LT(fit->normal_sigma_rad, 0.2 * kDeg) << seed;
  }
}

TEST(FitTrackWall, ACanIsNoWallAndTooFewSightingsAreNone) {
  // A can 0.9 m from the path passed over 1.6 m: its ranges curve by 0.3 m, no plane's do.
  std::vector<Vec2> x;
  std::vector<double> r;
  for (double s = -0.8; s <= 0.8; s += 0.02) {
    x.emplace_back(s, 0.0);
    r.push_back(std::hypot(s - 0.1, 0.9) - 0.03);
  }
  ProjectionOptions opt;
  EXPECT_FALSE(fit_track_wall(x, r, Vec2(0.0, 1.0), opt));
  EXPECT_FALSE(fit_track_wall({{0, 0}, {0.02, 0}, {0.04, 0}}, {1.0, 1.0, 1.0}, Vec2(0, 1), opt));
  // Standing still: no travel across the normal tells its direction.
  EXPECT_FALSE(fit_track_wall({{0, 0}, {0, 0}, {0, 0}, {0, 0}, {0, 0}}, {1, 1, 1, 1, 1}, Vec2(0, 1), opt));
}

// The detections of a wall track mapped through TrackFusion, with its wall fits on or off.
std::vector<FusedDetection> fuse(const std::vector<Detection>& t, bool walls) {
  ProjectionOptions opt;
  opt.max_cross_range_sigma_m = 0.0;
  opt.track_fusion_walls = walls;
  TrackFusion fusion(opt);
  return fuse_track(fusion, t, 1, 3);
}

TEST(TrackFusion, AWallsDetectionsArePlacedAlongItsNormal) {
  // Doppler ratios off by 0.03 (own points several cm off the wall), ranges within 1 mm: placed
  // by the wall's fit, every detection lies within 1 cm of its foot point on the wall (an early
  // fit releases a detection at a 5 mm standard error), most within 2 mm.
  const std::vector<Detection> t = wall_track(kNormal, 1.5, -1.0, 1.0, 0.03, 1e-3);
  const std::vector<FusedDetection> out = fuse(t, true);
  ASSERT_EQ(out.size(), t.size());
  long by_wall = 0;
  double own_error = 0.0;
  std::vector<double> errors;
  for (const FusedDetection& f : out) {
    const Vec2 x = f.detection.p_world_radar.head<2>();
    const Vec2 foot = x + (1.5 - kNormal.dot(x)) * kNormal;
    own_error = std::max(own_error, (own_planar_point(f.detection, 1)->head<2>() - foot).norm());
    if (!f.p_world) continue;
    ++by_wall;
    EXPECT_TRUE(f.by_wall);
    errors.push_back((f.p_world->head<2>() - foot).norm());
    EXPECT_LT(errors.back(), 0.01);
  }
  EXPECT_EQ(by_wall, static_cast<long>(t.size()));
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 2e-3);
  EXPECT_GT(own_error, 0.04);
  // Without wall fits the same track keeps its own angles.
  for (const FusedDetection& f : fuse(t, false)) EXPECT_FALSE(f.p_world);
}

TEST(TrackFusion, RatiosThatTurnRefuteAWall) {
  // Ranges a wall 30 deg off the path explains exactly, but ratios that turn from 0.8 to 0.2,
  // as a reflector's do when it is passed: a wall's ratio is its normal's n . x-hat along a
  // straight pass, so the ratios refute the wall (by 20 and more of their 0.01 standard errors)
  // and no detection is placed by it. With the ratios a wall's, the same ranges are its.
  std::vector<Detection> t = wall_track(kNormal, 1.5, -1.0, 1.0, 0.0, 1e-3);
  for (std::size_t k = 0; k < t.size(); ++k) {
    t[k].ratio = 0.8 - 0.6 * static_cast<double>(k) / static_cast<double>(t.size() - 1);
    t[k].ratio_sigma = 0.01;
  }
  for (const FusedDetection& f : fuse(t, true)) EXPECT_FALSE(f.by_wall);
  long by_wall = 0;
  for (const FusedDetection& f : fuse(wall_track(kNormal, 1.5, -1.0, 1.0, 0.01, 1e-3), true)) by_wall += f.by_wall;
  EXPECT_GE(by_wall, 90);
}

}  // namespace
}  // namespace omni
