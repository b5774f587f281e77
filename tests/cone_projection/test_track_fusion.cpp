// Track fusion (track_fusion.hpp): the ranges of a track trilaterate one round reflector, and
// every detection of the track is placed on the bearing to it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "cone_projection/pair_fusion.hpp"
#include "cone_projection/side2d.hpp"
#include "cone_projection/track_fusion.hpp"
#include "support/cone_geometry_fixtures.hpp"

namespace omni {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A radar driving along +x at y = 0, looking left (boresight +y), seeing a can of radius
// `radius_m` at `centre`: one detection per 2 cm of travel from x0 to x1. The Doppler ratio is
// the exact one plus `ratio_noise` (seeded), so each detection's own angle is off.
std::vector<Detection> can_track(const Vec2& centre, double radius_m, double x0, double x1, double ratio_noise,
                                 unsigned seed = 1, double range_noise_m = 0.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<Detection> out;
  for (double x = x0; x <= x1 + 1e-9; x += 0.02) {
    const Vec2 to = centre - Vec2(x, 0.0);
    const double range_m = to.norm() - radius_m + range_noise_m * unit(rng);
    const double ratio = to.x() / to.norm() + ratio_noise * unit(rng);
    out.push_back(testing_geo::left_looking_detection(x, range_m, ratio, std::max(ratio_noise, 1e-4), 7));
  }
  return out;
}

// The point of the can's surface that faces the radar of d.
Vec3 facing_point(const Detection& d, const Vec2& centre, double radius_m) {
  const Vec2 x = d.p_world_radar.head<2>();
  const Vec2 u = (centre - x).normalized();
  const Vec2 p = centre - radius_m * u;
  return Vec3(p.x(), p.y(), d.p_world_radar.z());
}

using testing_geo::fuse_track;
using testing_geo::positions;
using testing_geo::ranges;

TEST(FitTrackPoint, ExactRangesGiveTheCentreAndRadius) {
  const Vec2 centre(0.3, 0.8);
  const std::vector<Detection> t = can_track(centre, 0.033, -1.0, 1.0, 0.0);
  ProjectionOptions opt;
  const auto fit = fit_track_point(positions(t), ranges(t), Vec2(0.2, 0.6), opt);
  ASSERT_TRUE(fit);
  EXPECT_LT((fit->centre_xy - centre).norm(), 1e-5);
  EXPECT_NEAR(fit->radius_m, 0.033, 1e-5);
  EXPECT_LT(fit->rms_m, 1e-6);
  EXPECT_EQ(fit->n, static_cast<int>(t.size()));
}

TEST(FitTrackPoint, TheCovarianceCoversTheErrorOfNoisyRanges) {
  // 1 mm range noise, 40 seeds: the centre error stays within 4 standard deviations of the
  // fit's own covariance on every one, and the covariance is not absurdly loose (< 2 cm).
  const Vec2 centre(-0.4, 1.2);
  ProjectionOptions opt;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const std::vector<Detection> t = can_track(centre, 0.02, -1.2, 0.6, 0.0, seed, 1e-3);
    const auto fit = fit_track_point(positions(t), ranges(t), Vec2(-0.3, 1.0), opt);
    ASSERT_TRUE(fit) << seed;
    const Vec2 e = fit->centre_xy - centre;
    const double mahalanobis = std::sqrt(e.dot(fit->cov_xy.inverse() * e));
    EXPECT_LT(mahalanobis, 4.0) << seed;
    EXPECT_LT(std::sqrt(fit->cov_xy.trace()), 0.02) << seed;
  }
}

TEST(FitTrackPoint, AReflectorWhoseAspectBarelyChangesIsFittedAsAPoint) {
  // A pole 0.3 m off the path and 2-4 m ahead: over the track its aspect turns by a few degrees,
  // so its ranges are a point's; the radius earns no parameter (Akaike) and the point fit keeps
  // the bearing, 1 mm range noise, 20 seeds.
  const Vec2 centre(4.0, -0.3);
  ProjectionOptions opt;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    std::vector<Detection> t = can_track(centre, 0.04, 0.0, 1.6, 0.0, seed, 1e-3);
    const auto fit = fit_track_point(positions(t), ranges(t), Vec2(3.5, -0.2), opt);
    ASSERT_TRUE(fit) << seed;
    EXPECT_EQ(fit->radius_m, 0.0) << seed;
    const Vec2 x = positions(t).back();
    const double bearing_error = std::abs(std::atan2((fit->centre_xy - x).y(), (fit->centre_xy - x).x()) -
                                          std::atan2((centre - x).y(), (centre - x).x()));
    EXPECT_LT(bearing_error, 2.0 * kDeg) << seed;
  }
  // A can passed beside the path turns its aspect by 90 degrees: the radius is told and kept.
  const std::vector<Detection> side = can_track(Vec2(0.3, 0.8), 0.033, -1.0, 1.0, 0.0, 1, 1e-3);
  const auto fit = fit_track_point(positions(side), ranges(side), Vec2(0.2, 0.6), opt);
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->radius_m, 0.033, 0.01);
}

TEST(FitTrackPoint, AWallIsNotARoundReflector) {
  // A wall along y = 1: the specular range is 1 m from every position, the range curve of no
  // reflector within track_fusion_max_radius_m.
  std::vector<Vec2> x;
  std::vector<double> r;
  for (double s = -1.0; s <= 1.0; s += 0.02) {
    x.emplace_back(s, 0.0);
    r.push_back(1.0);
  }
  ProjectionOptions opt;
  EXPECT_FALSE(fit_track_point(x, r, Vec2(0.0, 0.99), opt));
}

TEST(FitTrackPoint, NeedsFourSightingsAndRangesToMatch) {
  ProjectionOptions opt;
  EXPECT_FALSE(fit_track_point({{0, 0}, {0.02, 0}, {0.04, 0}}, {1.0, 1.0, 1.0}, Vec2(0, 1), opt));
  EXPECT_FALSE(fit_track_point({{0, 0}, {0.02, 0}, {0.04, 0}, {0.06, 0}}, {1.0, 1.0, 1.0}, Vec2(0, 1), opt));
}

TEST(TrackFusion, PlacesNoisyAnglesOnTheReflector) {
  // Doppler ratios off by 0.02 (own points up to several cm off), exact ranges: every detection
  // is mapped, on the can's facing surface within 1 mm.
  const Vec2 centre(0.1, 0.9);
  const std::vector<Detection> t = can_track(centre, 0.033, -0.8, 0.8, 0.02);
  ProjectionOptions opt;
  opt.max_cross_range_sigma_m = 0.0;  // no gate: the comparison is with every own point
  TrackFusion fusion(opt);
  const std::vector<FusedDetection> out = fuse_track(fusion, t, 1, 7);
  ASSERT_EQ(out.size(), t.size());
  double own_error = 0.0;
  for (const FusedDetection& f : out) {
    ASSERT_TRUE(f.p_world);
    EXPECT_EQ(f.side, 1);
    const Vec3 truth = facing_point(f.detection, centre, 0.033);
    EXPECT_LT((*f.p_world - truth).norm(), 1e-3);
    own_error = std::max(own_error, (*own_planar_point(f.detection, 1) - truth).norm());
  }
  EXPECT_GT(own_error, 0.02);  // the detections' own angles were far off
  EXPECT_EQ(fusion.fused(), static_cast<long>(t.size()));
  EXPECT_TRUE(fusion.flush().empty());
}

// One track that follows reflector a (detections `first`), then reflector b (`second`), fused
// without a gate: how many of each part are placed within `tolerance_m` of their own reflector.
struct SwitchedTrack {
  long on_a = 0, on_b = 0, n_a = 0, n_b = 0;
};
SwitchedTrack fuse_switched_track(std::vector<Detection> first, const std::vector<Detection>& second, const Vec2& a,
                                  const Vec2& b, double radius_m, double tolerance_m) {
  SwitchedTrack out;
  out.n_a = static_cast<long>(first.size());
  out.n_b = static_cast<long>(second.size());
  const double switch_x = first.back().p_world_radar.x();
  first.insert(first.end(), second.begin(), second.end());
  ProjectionOptions opt;
  opt.max_cross_range_sigma_m = 0.0;
  TrackFusion fusion(opt);
  const std::vector<FusedDetection> fused = fuse_track(fusion, first, 1, 7);
  EXPECT_EQ(fused.size(), first.size());
  for (const FusedDetection& f : fused) {
    if (!f.p_world) continue;
    const bool on_first = f.detection.p_world_radar.x() <= switch_x + 1e-9;
    const Vec3 truth = facing_point(f.detection, on_first ? a : b, radius_m);
    if ((*f.p_world - truth).norm() < tolerance_m) ++(on_first ? out.on_a : out.on_b);
  }
  return out;
}

TEST(TrackFusion, ATrackThatMovesOnToAnotherReflectorIsSplit) {
  // Where two reflectors' peaks cross, a track can follow the other one: its first metre is can
  // A's, its second can B's. The part that no longer fits A's fit starts a segment of its own,
  // and both parts are placed on their own cans (noisy own angles: 0.02 in the ratio).
  const Vec2 a(0.1, 0.9), b(1.3, 1.1);
  const SwitchedTrack t = fuse_switched_track(can_track(a, 0.033, -0.8, 0.2, 0.02, 3),
                                              can_track(b, 0.033, 0.22, 1.2, 0.02, 4), a, b, 0.033, 5e-3);
  EXPECT_GE(t.on_a, static_cast<long>(0.9 * 51));  // 51 detections of A
  EXPECT_GE(t.on_b, static_cast<long>(0.9 * 50));  // 50 of B
}

TEST(TrackFusion, WherePeaksCrossTheRatioTellsTheSwitchBeforeTheRanges) {
  // Two chair legs 15 cm apart at the same range where the track switches from A to B: the
  // ranges part by only 2.4 mm per 2 cm of travel (their ratios differ by 0.12), within the fit's
  // 2 mm range noise for several detections, while the fit bends towards B. The ratios differ
  // at once (by 6 of their standard errors): B's part starts its own segment there and is placed
  // on B, not on a fit of both (measured: 32 of 35 within 1 cm; 28 without the ratio test).
  const Vec2 a(0.0, 1.2);
  const double r_switch = (a - Vec2(0.3, 0.0)).norm();
  const Vec2 b(0.15, std::sqrt(r_switch * r_switch - 0.15 * 0.15));
  const SwitchedTrack t = fuse_switched_track(can_track(a, 0.012, -1.0, 0.3, 0.02, 5, 2e-3),
                                              can_track(b, 0.012, 0.32, 1.0, 0.02, 6, 2e-3), a, b, 0.012, 0.01);
  std::printf("on A %ld of %ld, on B %ld of %ld\n", t.on_a, t.n_a, t.on_b, t.n_b);
  EXPECT_GE(t.on_a, static_cast<long>(0.9 * t.n_a));
  EXPECT_GE(t.on_b, static_cast<long>(0.9 * t.n_b));
}

TEST(TrackFusion, ADetectionWaitsAtMostMaxWaitDetections) {
  // A reflector far ahead on the path: the ranges barely curve and no fit places it within
  // release_sigma; still, detection k is out by the time detection k + max_wait arrives.
  const std::vector<Detection> t = can_track(Vec2(6.0, 0.05), 0.03, 0.0, 2.0, 0.01);
  ProjectionOptions opt;
  opt.track_fusion_max_wait = 10;
  TrackFusion fusion(opt);
  std::size_t released = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    released += fusion.push(t[k], 1).size();
    if (k >= 10) {
      EXPECT_GE(released, k - 10 + 1) << k;
    }
  }
  released += fusion.end_track(7).size();
  EXPECT_EQ(released, t.size());
}

TEST(TrackFusion, ALongTrackFitsItsNewestSightings) {
  // 2500 detections of one reflector (a track longer than the fit keeps): every one is still
  // released and placed on the reflector, with bounded work per detection.
  const Vec2 centre(0.0, 1.0);
  const std::vector<Detection> t = can_track(centre, 0.03, -25.0, 25.0, 0.01);
  ASSERT_GT(t.size(), 2400u);
  ProjectionOptions opt;
  opt.max_cross_range_sigma_m = 0.0;
  TrackFusion fusion(opt);
  std::size_t released = 0, near = 0;
  auto count = [&](const std::vector<FusedDetection>& part) {
    for (const FusedDetection& f : part) {
      ++released;
      if (f.p_world && (*f.p_world - facing_point(f.detection, centre, 0.03)).norm() < 1e-3) ++near;
    }
  };
  for (const Detection& d : t) count(fusion.push(d, 1));
  count(fusion.end_track(7));
  EXPECT_EQ(released, t.size());
  // Far along the path the reflector lies outside the 80 deg field of view, where nothing is
  // placed; inside it every detection is on the reflector.
  std::size_t in_fov = 0;
  for (const Detection& d : t) {
    const Vec2 to = centre - d.p_world_radar.head<2>();
    if (std::atan2(std::abs(to.x()), to.y()) <= opt.fov_azimuth_deg * kDeg) ++in_fov;
  }
  EXPECT_GT(in_fov, 500u);
  EXPECT_GE(near, in_fov - 5);
}

TEST(TrackFusion, YoungTracksWaitAndEndedTracksRelease) {
  const std::vector<Detection> t = can_track(Vec2(0.0, 1.0), 0.03, -0.5, 0.5, 0.01);
  ProjectionOptions opt;
  TrackFusion fusion(opt);
  for (int k = 0; k + 1 < opt.track_fusion_min_detections; ++k) EXPECT_TRUE(fusion.push(t[k], 1).empty());
  const auto out = fusion.end_track(7);
  EXPECT_EQ(out.size(), static_cast<std::size_t>(opt.track_fusion_min_detections - 1));
  EXPECT_TRUE(fusion.end_track(7).empty());  // forgotten
}

TEST(TrackFusion, TheTracksSideIsKept) {
  // On a straight path a reflector and its mirror image across the path have the same ranges:
  // the side comes from the caller (side2d's looking side, forward2d's track decision), and a
  // track declared right of the path (the radar turned to look right) is placed at the mirror
  // points, never across.
  const Vec2 centre(0.0, 1.0);
  std::vector<Detection> t = can_track(centre, 0.03, -0.6, 0.6, 0.005);
  for (Detection& d : t) d.q_world_radar = Eigen::Quaterniond(Eigen::AngleAxisd(-90.0 * kDeg, Vec3::UnitZ()));
  ProjectionOptions opt;
  TrackFusion fusion(opt);
  const std::vector<FusedDetection> out = fuse_track(fusion, t, -1, 7);
  ASSERT_EQ(out.size(), t.size());
  for (const FusedDetection& f : out) {
    ASSERT_TRUE(f.p_world);
    Vec3 mirror = facing_point(f.detection, centre, 0.03);
    mirror.y() = -mirror.y();
    EXPECT_LT((*f.p_world - mirror).norm(), 2e-3);
  }
}

// Two radars 0.4 m apart in height on a body flying along +x at z = 1.3, looking left (yaw_deg
// 90) or right (-90), both seeing a reflector: a point at `p` (pole: false) or a vertical pole at
// p.xy of radius `radius_m`, which each radar sees at its own height. One pair per 2 cm; `own` is
// a deliberately offset intersection (the pair's own point), 3 cm off.
struct PairSighting {
  Detection a, b;
  std::vector<WeightedPoint> own;
};
std::vector<PairSighting> pair_track(const Vec3& p, bool pole, double radius_m, double yaw_deg = 90.0) {
  std::vector<PairSighting> out;
  for (double x = -1.0; x <= 1.0 + 1e-9; x += 0.02) {
    PairSighting s;
    for (int k = 0; k < 2; ++k) {
      Detection& d = k == 0 ? s.a : s.b;
      d.p_world_radar = Vec3(x, 0.0, k == 0 ? 1.5 : 1.1);
      d.v_dir_world = Vec3::UnitX();
      d.q_world_radar = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_deg * kDeg, Vec3::UnitZ()));
      Vec3 to = p - d.p_world_radar;
      if (pole) to.z() = 0.0;
      d.range_m = to.norm() - radius_m;
      d.track_id = 3 + k;
    }
    Vec3 facing = s.a.p_world_radar;
    Vec3 to = p - facing;
    if (pole) to.z() = 0.0;
    facing += s.a.range_m * to.normalized();
    s.own.push_back({facing + Vec3(0.0, 0.03, 0.0), 1.0});
    out.push_back(s);
  }
  return out;
}

std::vector<FusedPair> fuse_pairs(const std::vector<PairSighting>& track) {
  ProjectionOptions opt;
  PairFusion fusion(opt);
  std::vector<FusedPair> out;
  for (const PairSighting& s : track) {
    auto part = fusion.push(s.a, s.b, s.own);
    out.insert(out.end(), part.begin(), part.end());
  }
  auto rest = fusion.end_track(0, 3);
  out.insert(out.end(), rest.begin(), rest.end());
  EXPECT_TRUE(fusion.flush().empty());
  return out;
}

TEST(PairFusion, BothRadarsRangesPlaceAPointReflector) {
  const Vec3 p(0.2, 1.0, 1.25);
  const std::vector<PairSighting> track = pair_track(p, false, 0.0);
  const std::vector<FusedPair> out = fuse_pairs(track);
  ASSERT_EQ(out.size(), track.size());
  for (const FusedPair& f : out) {
    ASSERT_TRUE(f.p_world);
    EXPECT_LT((*f.p_world - p).norm(), 1e-3);  // not the 3 cm offset own point
  }
}

// Median normalised squared error (2 degrees of freedom: 1.39 when right) of the final pair fit
// of a point reflector over 100 passes whose odometry walks 5 mm per sqrt(m), both radars with
// the body; the fit told the walk (walk_per_sqrt_m) or not.
double pair_fit_nees(double walk_per_sqrt_m) {
  const Vec3 p(0.9, 0.8, 1.25);
  std::vector<double> nees;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> step(0.0, 0.005 * std::sqrt(0.02));
    ProjectionOptions opt;
    opt.track_fusion_walk_per_sqrt_m = walk_per_sqrt_m;
    PairFusion fusion(opt);
    fusion.report_fits(true);
    std::vector<PairSighting> track = pair_track(p, false, 0.0);
    Vec3 walk = Vec3::Zero();
    for (PairSighting& s : track) {
      walk += Vec3(step(rng), step(rng), 0.0);
      s.a.p_world_radar += walk;  // the odometry's positions; the ranges stay the true ones
      s.b.p_world_radar += walk;
      fusion.push(s.a, s.b, s.own);
    }
    fusion.end_track(0, 3);
    const std::vector<PairFit> fits = fusion.take_fits();
    if (fits.empty() || !fits.back().final) continue;
    // Where the reflector lies in the odometry's frame as it stands at the newest pair.
    const Eigen::Vector2d e = (fits.back().centre - (p + walk)).head<2>();
    nees.push_back(e.dot(fits.back().cov.topLeftCorner<2, 2>().inverse() * e));
  }
  EXPECT_GT(nees.size(), 80u);
  if (nees.empty()) return 1e9;
  std::sort(nees.begin(), nees.end());
  return nees[nees.size() / 2];
}

TEST(PairFusion, TheFitsCovarianceHoldsTheOdometrysWalk) {
  // The walk moves both radars alike: 0 between a pair's two sightings, the body's travel
  // between pairs (generalised least squares, as the planar track fits').
  const double told = pair_fit_nees(0.005), untold = pair_fit_nees(0.0);
  std::printf("pair fit median NEES: told the walk %.2f, not told %.1f\n", told, untold);
  EXPECT_GT(told, 0.3);
  EXPECT_LT(told, 4.0);
  EXPECT_GT(untold, 10.0);
}

TEST(PairFusion, APoleEchoesAtEachRadarsOwnHeight) {
  // A vertical pole: the ranges are a cylinder's, and each pair is placed on the pole's
  // surface at radar a's height.
  const Vec3 axis(0.1, 0.9, 0.0);
  const std::vector<PairSighting> track = pair_track(axis, true, 0.03);
  const std::vector<FusedPair> out = fuse_pairs(track);
  ASSERT_EQ(out.size(), track.size());
  for (const FusedPair& f : out) {
    ASSERT_TRUE(f.p_world);
    EXPECT_NEAR(f.p_world->z(), 1.5, 1e-9);
    EXPECT_NEAR((f.p_world->head<2>() - axis.head<2>()).norm(), 0.03, 1e-3);
  }
}

// The fits PairFusion reports for the pass alignment: one per refit, the ending pair's last as
// final. A point's centre and a pole's whose radius the fit told are the same from any side; a
// wire (a pole of no radius) is fitted at the surface the radars faced and is not.
TEST(PairFusion, ReportsItsFitsAndWhetherTheyAreTheSameFromAnywhere) {
  struct Case {
    Vec3 p;
    bool pole;
    double radius_m;
    bool same_from_anywhere;
  };
  for (const Case& c : {Case{Vec3(0.2, 1.0, 1.25), false, 0.0, true}, Case{Vec3(0.1, 0.9, 0.0), true, 0.03, true},
                        Case{Vec3(0.1, 0.9, 0.0), true, 0.0, false}}) {
    PairFusion fusion{ProjectionOptions{}};
    fusion.report_fits(true);
    const std::vector<PairSighting> track = pair_track(c.p, c.pole, c.radius_m);
    for (const PairSighting& s : track) fusion.push(s.a, s.b, s.own);
    std::vector<PairFit> fits = fusion.take_fits();
    EXPECT_EQ(fits.size(),
              track.size() - static_cast<std::size_t>(ProjectionOptions{}.track_fusion_min_detections) + 1);
    EXPECT_TRUE(fusion.take_fits().empty());  // taken
    for (const PairFit& f : fits) EXPECT_FALSE(f.final);
    fusion.end_track(0, 3);
    fits = fusion.take_fits();
    ASSERT_EQ(fits.size(), 1u);
    EXPECT_TRUE(fits[0].final);
    EXPECT_EQ(fits[0].track_a, 3);
    EXPECT_EQ(fits[0].track_b, 4);
    EXPECT_EQ(fits[0].vertical, c.pole);
    EXPECT_EQ(fits[0].same_from_anywhere, c.same_from_anywhere) << c.radius_m;
    EXPECT_LT((fits[0].centre.head<2>() - c.p.head<2>()).norm(),
              2e-3 + c.radius_m * (c.same_from_anywhere ? 0.0 : 1.0));
  }
}

TEST(PairFusion, AFitOutOfTheRadarsViewIsNotUsed) {
  // The ranges of a straight pass are the same from a point and from its mirror image across
  // the path: with the radars looking right, a fit on the left is that mirror image, not the
  // reflector, so every pair keeps its own points.
  const std::vector<PairSighting> track = pair_track(Vec3(0.2, 1.0, 1.25), false, 0.0, -90.0);
  for (const FusedPair& f : fuse_pairs(track)) EXPECT_FALSE(f.p_world);
}

TEST(PairFusion, OwnIntersectionsFarFromTheFitDoNotVetoIt) {
  // Own intersections carry each detection's v_D / v_R, and with it the odometry's velocity
  // noise: decimetres off where the ranges place the reflector to a millimetre. The fit is used.
  std::vector<PairSighting> track = pair_track(Vec3(0.2, 1.0, 1.25), false, 0.0);
  for (PairSighting& s : track) s.own.front().p_world += Vec3(0.0, 0.3, 0.0);
  for (const FusedPair& f : fuse_pairs(track)) {
    ASSERT_TRUE(f.p_world);
    EXPECT_LT((*f.p_world - Vec3(0.2, 1.0, 1.25)).norm(), 1e-3);
  }
}

}  // namespace
}  // namespace omni
