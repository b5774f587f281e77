// ring3d: the reprojection circle, its FOV clip and its voxel traversal, over range, alpha,
// velocity direction and mount.
#include <gtest/gtest.h>

#include <map>
#include <tuple>

#include "cone_projection/ring3d.hpp"
#include "support/cone_geometry_fixtures.hpp"

namespace omni {
namespace {

using namespace testing_geo;

const Vec3 kVelocities[] = {Vec3(1, 0, 0), Vec3(0.6, 0.8, 0), Vec3(0.7, 0, 0.7), Vec3(0, 0, -1), Vec3(-0.3, 0.5, 0.2)};
struct MountSpec {
  double yaw_deg, pitch_deg, roll_deg;
  bool inverted;
};
const MountSpec kMounts[] = {
    {90, 0, 0, false}, {0, 0, 0, false}, {0, 25, 0, false}, {-90, 0, 0, true}, {35, -20, 10, false}};
struct FovSpec {
  double az_deg, el_deg;
};
const FovSpec kFovs[] = {{80, 15}, {45, 40}, {180, 90}, {120, 5}};
const Vec3 kRadarPosition(1.3, -0.7, 1.1);

using Params = std::tuple<double, double, int, int>;  // range, alpha, velocity, mount
class Ring3dGeometry : public ::testing::TestWithParam<Params> {
 protected:
  Detection detection() const {
    const auto [range_m, alpha_deg, vi, mi] = GetParam();
    const MountSpec& m = kMounts[mi];
    return detection_at(range_m, alpha_deg, kRadarPosition,
                        mount_rotation(m.yaw_deg, m.pitch_deg, m.roll_deg, m.inverted), kVelocities[vi]);
  }
};

bool in_intervals(double phi, const std::vector<AngleInterval>& intervals) {
  for (const AngleInterval& iv : intervals) {
    if (phi >= iv.begin_rad && phi <= iv.end_rad) return true;
  }
  return false;
}

double distance_to_boundary(double phi, const std::vector<AngleInterval>& intervals) {
  double best = 1e9;
  for (const AngleInterval& iv : intervals)
    best = std::min({best, std::abs(phi - iv.begin_rad), std::abs(phi - iv.end_rad)});
  return best;
}

TEST_P(Ring3dGeometry, RingPointsLieAtRangeAndAlpha) {
  const Detection d = detection();
  const double alpha = std::acos(d.ratio);
  const Circle3 c = ring_circle(d);
  EXPECT_NEAR(c.radius, d.range_m * std::sin(alpha), 1e-12);
  for (int i = 0; i < 64; ++i) {
    const Vec3 los = circle_point(c, i * 2.0 * M_PI / 64) - d.p_world_radar;
    EXPECT_NEAR(los.norm(), d.range_m, 1e-9 * d.range_m);
    EXPECT_NEAR(std::acos(los.normalized().dot(d.v_dir_world)), alpha, 1e-7);
  }
}

TEST_P(Ring3dGeometry, FovClipKeepsExactlyTheVisiblePoints) {
  const Detection d = detection();
  const Circle3 c = ring_circle(d);
  const Iso3 T = detection_pose(d);
  for (const FovSpec& fov : kFovs) {
    const auto intervals = clip_arc_to_fov(c, T, fov.az_deg, fov.el_deg);
    for (std::size_t i = 0; i < intervals.size(); ++i) {
      EXPECT_GE(intervals[i].begin_rad, 0.0);
      EXPECT_LE(intervals[i].end_rad, 2.0 * M_PI);
      EXPECT_LT(intervals[i].begin_rad, intervals[i].end_rad);
      if (i > 0) {
        EXPECT_GT(intervals[i].begin_rad, intervals[i - 1].end_rad);
      }
    }
    const int n = 8000;
    for (int i = 0; i < n; ++i) {
      const double phi = (i + 0.5) * 2.0 * M_PI / n;
      const Vec3 d_radar = T.inverse() * circle_point(c, phi);
      const bool visible = sees(d_radar, fov.az_deg, fov.el_deg);
      if (visible != in_intervals(phi, intervals)) {
        EXPECT_LT(distance_to_boundary(phi, intervals), 1e-6)
            << "phi " << phi << " visible " << visible << " fov " << fov.az_deg << "/" << fov.el_deg;
      }
    }
  }
}

TEST_P(Ring3dGeometry, ArcVoxelsAreDistinctVisibleAndWeightedByArcLength) {
  const Detection d = detection();
  const Circle3 c = ring_circle(d);
  const Iso3 T = detection_pose(d);
  for (const double res : {0.05, 0.02}) {
    const FovSpec fov = kFovs[0];
    const auto intervals = clip_arc_to_fov(c, T, fov.az_deg, fov.el_deg);
    const auto voxels = arc_voxels(c, intervals, res);
    double total_angle = 0.0;
    for (const AngleInterval& iv : intervals) total_angle += iv.length();
    if (total_angle * c.radius < 1e-9) {
      // Nothing of the arc is visible: no voxel, and no sample of the circle in the FOV (the
      // skip must be earned, not a run that checks nothing).
      EXPECT_TRUE(voxels.empty());
      int visible = 0;
      for (int i = 0; i < 8000; ++i)
        visible += sees(T.inverse() * circle_point(c, (i + 0.5) * 2.0 * M_PI / 8000), fov.az_deg, fov.el_deg) ? 1 : 0;
      EXPECT_EQ(visible, 0);
      continue;
    }
    ASSERT_FALSE(voxels.empty());
    double sum = 0.0;
    for (std::size_t i = 0; i < voxels.size(); ++i) {
      sum += voxels[i].weight;
      EXPECT_GT(voxels[i].weight, 0.0);
      if (i > 0) {
        EXPECT_LT(voxels[i - 1].key, voxels[i].key);  // each voxel once
      }
      // The centre sees the target direction inside the FOV, up to half a voxel diagonal.
      const Vec3 centre = voxel_centre(voxels[i].key, res);
      const Vec3 local = T.inverse() * centre;
      const double half_diag = 0.5 * std::sqrt(3.0) * res;
      const double tol_az = std::atan2(half_diag, std::max(1e-9, local.head<2>().norm()));
      const double tol_el = std::atan2(half_diag, local.norm());
      EXPECT_LE(std::abs(std::atan2(local.y(), local.x())), fov.az_deg * kDeg + tol_az);
      EXPECT_LE(std::abs(std::atan2(local.z(), local.head<2>().norm())), fov.el_deg * kDeg + tol_el);
      EXPECT_LE(point_circle_distance(centre, c), half_diag + 1e-12);
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);

    // Brute force: fine samples along the arc, counted per voxel.
    const double step = res / 100.0 / c.radius;
    std::vector<VoxelKey> samples;
    for (const AngleInterval& iv : intervals) {
      for (double phi = iv.begin_rad + 0.5 * step; phi < iv.end_rad; phi += step) {
        samples.push_back(voxel_key(circle_point(c, phi), res));
      }
    }
    std::sort(samples.begin(), samples.end());
    std::map<VoxelKey, double> counts;
    for (const VoxelKey& k : samples) counts[k] += 1.0;
    const auto n = static_cast<long>(samples.size());
    const double tol = 3.0 / static_cast<double>(n) + 1e-9;
    std::size_t matched = 0;
    for (const WeightedVoxel& v : voxels) {
      const auto it = counts.find(v.key);
      const double expected = it == counts.end() ? 0.0 : it->second / static_cast<double>(n);
      EXPECT_NEAR(v.weight, expected, tol);
      if (it != counts.end()) ++matched;
    }
    EXPECT_EQ(matched, counts.size());  // every voxel the samples touch is in the result
  }
}

INSTANTIATE_TEST_SUITE_P(Sweep, Ring3dGeometry,
                         ::testing::Combine(::testing::Values(0.5, 2.5, 4.0),
                                            ::testing::Values(10.0, 60.0, 90.0, 150.0), ::testing::Range(0, 5),
                                            ::testing::Range(0, 5)));

TEST(Ring3d, ElevationDoaNarrowsTheArcAroundTheTarget) {
  // A drone at 2 m flying +x with a forward radar pitched 20 deg down and three receivers.
  const Vec3 p(0.0, 0.0, 2.0), v(1.0, 0.0, 0.0), target(2.0, 1.0, 1.2);
  const Eigen::Quaterniond q = mount_rotation(0.0, 20.0, 0.0);
  const Detection d = detection_of(target, p, q, v);
  const Circle3 c = ring_circle(d);
  const Iso3 T = detection_pose(d);
  const Vec3 local = T.inverse() * target;
  const double el_true = std::atan2(local.z(), local.head<2>().norm());
  const double tol = 4.0 * kDeg;
  const SensorWindow fov = fov_window(80.0, 40.0);
  const auto wide = clip_arc(c, T, fov);
  const auto narrow = clip_arc(c, T, narrow_by_doa(fov, std::nullopt, el_true, tol));
  double wide_len = 0.0, narrow_len = 0.0;
  for (const auto& iv : wide) wide_len += iv.length();
  for (const auto& iv : narrow) narrow_len += iv.length();
  EXPECT_LT(narrow_len, 0.5 * wide_len);
  ASSERT_FALSE(narrow.empty());
  for (const auto& iv : narrow) {
    for (int i = 0; i <= 100; ++i) {
      const Vec3 q_local = T.inverse() * circle_point(c, iv.begin_rad + iv.length() * i / 100.0);
      EXPECT_LE(std::abs(std::atan2(q_local.z(), q_local.head<2>().norm()) - el_true), tol + 1e-9);
    }
  }
  const double res = 0.03;
  const auto voxels = arc_voxels(c, narrow, res);
  const VoxelKey target_key = voxel_key(target, res);
  EXPECT_TRUE(std::any_of(voxels.begin(), voxels.end(), [&](const WeightedVoxel& w) { return w.key == target_key; }));

  ProjectionOptions opt;
  opt.fov_elevation_deg = 40.0;
  opt.doa_tolerance_deg = 4.0;
  const Ring3dResult r = project_ring3d(d, opt, res, std::nullopt, el_true);
  EXPECT_EQ(r.reject, ProjectionReject::None);
  EXPECT_EQ(r.voxels.size(), voxels.size());
}

TEST(Ring3d, ElevationWeightingFavoursTheBeamPlaneAndKeepsOneHit) {
  // A left-looking radar flying along +x; a detection at 90 deg: the ring is the circle of
  // radius 2 in the plane x = 0, its visible arc +-15 deg about the beam plane z = 0.
  const Eigen::Quaterniond q_left(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
  const Detection d = detection_at(2.0, 90.0, Vec3::Zero(), q_left, Vec3::UnitX());
  ProjectionOptions opt;
  const double res = 0.025;
  const Ring3dResult uniform = project_ring3d(d, opt, res);
  opt.ring_elevation_sigma_deg = 2.0;
  const Ring3dResult weighted = project_ring3d(d, opt, res);
  ASSERT_FALSE(uniform.voxels.empty());
  ASSERT_EQ(weighted.voxels.size(), uniform.voxels.size());  // the same voxels, other weights
  double sum = 0.0, at_plane_uniform = 0.0, at_plane_weighted = 0.0, far_weighted = 0.0;
  for (std::size_t i = 0; i < weighted.voxels.size(); ++i) {
    EXPECT_EQ(weighted.voxels[i].key, uniform.voxels[i].key);
    sum += weighted.voxels[i].weight;
    const double z = voxel_centre(weighted.voxels[i].key, res).z();
    if (std::abs(z) < res) {
      at_plane_uniform += uniform.voxels[i].weight;
      at_plane_weighted += weighted.voxels[i].weight;
    }
    if (std::abs(z) > 2.0 * std::tan(8.0 * M_PI / 180.0)) far_weighted += weighted.voxels[i].weight;
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);  // still one hit per detection
  EXPECT_GT(at_plane_weighted, 3.0 * at_plane_uniform);
  EXPECT_LT(far_weighted, 1e-3);  // beyond 4 sigma
  // sigma 0 leaves the arc-length weights.
  std::vector<WeightedVoxel> same = uniform.voxels;
  weight_by_elevation(same, detection_pose(d), 0.0, res);
  for (std::size_t i = 0; i < same.size(); ++i) EXPECT_EQ(same[i].weight, uniform.voxels[i].weight);
}

TEST(Ring3d, ZeroRadiusRingIsOneVoxel) {
  const Detection d = detection_at(1.5, 0.0, Vec3(0.1, 0.2, 0.3), Eigen::Quaterniond::Identity(), Vec3::UnitX());
  const Circle3 c = ring_circle(d);
  EXPECT_DOUBLE_EQ(c.radius, 0.0);
  const auto intervals = clip_arc_to_fov(c, detection_pose(d), 80.0, 15.0);
  ASSERT_EQ(intervals.size(), 1u);
  const auto voxels = arc_voxels(c, intervals, 0.02);
  ASSERT_EQ(voxels.size(), 1u);
  EXPECT_EQ(voxels[0].key, voxel_key(Vec3(1.6, 0.2, 0.3), 0.02));
  EXPECT_DOUBLE_EQ(voxels[0].weight, 1.0);
}

TEST(Ring3d, RingBehindTheSensorIsRejected) {
  ProjectionOptions opt;
  const Detection behind = detection_at(2.0, 150.0, Vec3::Zero(), Eigen::Quaterniond::Identity(), Vec3::UnitX());
  const Ring3dResult r = project_ring3d(behind, opt, 0.02);
  EXPECT_EQ(r.reject, ProjectionReject::OutsideFov);
  EXPECT_TRUE(r.voxels.empty());
  const Detection ahead = detection_at(2.0, 30.0, Vec3::Zero(), Eigen::Quaterniond::Identity(), Vec3::UnitX());
  const Ring3dResult a = project_ring3d(ahead, opt, 0.02);
  EXPECT_EQ(a.reject, ProjectionReject::None);
  double sum = 0.0;
  for (const auto& v : a.voxels) sum += v.weight;
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

TEST(Ring3d, BadArgumentsThrow) {
  Circle3 c;
  c.radius = 1.0;
  EXPECT_THROW(arc_voxels(c, {{0.0, 1.0}}, 0.0), std::invalid_argument);
  EXPECT_THROW(fov_window(0.0, 10.0), std::invalid_argument);
  EXPECT_THROW(fov_window(10.0, 95.0), std::invalid_argument);
  Detection d;
  d.v_dir_world = Vec3::Zero();
  EXPECT_THROW(ring_circle(d), std::invalid_argument);
}

}  // namespace
}  // namespace omni
