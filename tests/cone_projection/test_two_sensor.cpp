// two_sensor3d: intersecting two radars' reprojection circles, resolving the mirror point,
// associating detections.
#include <gtest/gtest.h>

#include <random>
#include <tuple>

#include "cone_projection/ring3d.hpp"
#include "cone_projection/two_sensor3d.hpp"
#include "support/cone_geometry_fixtures.hpp"

namespace omni {
namespace {

using namespace testing_geo;

// A body pose with two radars on lever arms; both radars move with the body's velocity.
struct Rig {
  Vec3 p_body = Vec3(0.5, -1.0, 1.5);
  Eigen::Quaterniond q_body = Eigen::Quaterniond::Identity();
  Vec3 arm_a, arm_b;  // body frame
  Eigen::Quaterniond mount_a, mount_b;
  Vec3 p_a() const { return p_body + q_body * arm_a; }
  Vec3 p_b() const { return p_body + q_body * arm_b; }
  Eigen::Quaterniond q_a() const { return q_body * mount_a; }
  Eigen::Quaterniond q_b() const { return q_body * mount_b; }
};

// Rigs: stacked left-looking, side-by-side forward, forward + left, stacked pitched down/up.
Rig make_rig(int kind, const Vec3& v) {
  Rig r;
  r.q_body = Eigen::Quaterniond(Eigen::AngleAxisd(std::atan2(v.y(), v.x()), Vec3::UnitZ()));
  switch (kind) {
    case 0:
      r.arm_a = Vec3(0, 0.2, 0.3);
      r.arm_b = Vec3(0, 0.2, -0.3);
      r.mount_a = r.mount_b = mount_rotation(90, 0, 0);
      break;
    case 1:
      r.arm_a = Vec3(0.2, 0.25, 0);
      r.arm_b = Vec3(0.2, -0.25, 0);
      r.mount_a = mount_rotation(20, 0, 0);
      r.mount_b = mount_rotation(-20, 0, 0, true);
      break;
    case 2:
      r.arm_a = Vec3(0.3, 0, 0.1);
      r.arm_b = Vec3(0, 0.25, -0.1);
      r.mount_a = mount_rotation(0, 0, 0);
      r.mount_b = mount_rotation(70, 10, 0);
      break;
    default:
      r.arm_a = Vec3(0.2, 0, 0.4);
      r.arm_b = Vec3(0.2, 0, -0.4);
      r.mount_a = mount_rotation(30, 15, 0);
      r.mount_b = mount_rotation(30, -15, 0);
      break;
  }
  return r;
}

// A random target both radars see inside fov (az/el half-angles), 0.5 .. 4 m from radar a.
Vec3 visible_target(const Rig& rig, double az_deg, double el_deg, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), range(0.5, 4.0);
  for (int tries = 0; tries < 10000; ++tries) {
    const double az = u(rng) * az_deg * kDeg, el = u(rng) * el_deg * kDeg;
    const Vec3 t = rig.p_a() + rig.q_a() * (range(rng) * Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                                                              std::sin(el)));
    const Vec3 seen_b = rig.q_b().conjugate() * (t - rig.p_b());
    if (seen_b.norm() > 0.3 && seen_b.norm() < 4.5 && sees(seen_b, az_deg, el_deg)) return t;
  }
  ADD_FAILURE() << "no common target found";
  return Vec3::Zero();
}

double nearest(const TwoSensorResult& r, const Vec3& t) {
  double best = 1e9;
  for (const auto& wp : r.points) best = std::min(best, (wp.p_world - t).norm());
  return best;
}

const Vec3 kVelocities[] = {Vec3(1, 0, 0), Vec3(0.6, 0.8, 0), Vec3(0.8, 0, 0.6)};

using Params = std::tuple<int, int>;  // velocity, rig
class TwoSensorExact : public ::testing::TestWithParam<Params> {};

TEST_P(TwoSensorExact, TranslatingBodyRecoversTheTargetAndItsMirror) {
  const auto [vi, kind] = GetParam();
  const Vec3 v = kVelocities[vi].normalized();
  const Rig rig = make_rig(kind, v);
  ProjectionOptions opt;
  opt.fov_azimuth_deg = 80.0;
  opt.fov_elevation_deg = 60.0;
  std::mt19937_64 rng(static_cast<unsigned>(100 * vi + kind));
  for (int i = 0; i < 40; ++i) {
    const Vec3 t = visible_target(rig, opt.fov_azimuth_deg, opt.fov_elevation_deg, rng);
    const TwoSensorResult r =
        intersect_two_sensors(detection_of(t, rig.p_a(), rig.q_a(), v), detection_of(t, rig.p_b(), rig.q_b(), v), opt);
    ASSERT_EQ(r.reject, TwoSensorReject::None) << "target " << t.transpose();
    EXPECT_LT(r.gap_m, 1e-9);
    EXPECT_LT(nearest(r, t), 1e-6);
    double sum = 0.0;
    for (const auto& wp : r.points) sum += wp.weight;
    EXPECT_NEAR(sum, 1.0, 1e-12);
    if (r.points.size() == 2) {  // the other one is the mirror image about the sensors' plane
      const Vec3 m = v.cross(rig.p_b() - rig.p_a()).normalized();
      const Vec3 mirror = t - 2.0 * (t - rig.p_a()).dot(m) * m;
      EXPECT_LT(nearest(r, mirror), 1e-6);
      EXPECT_DOUBLE_EQ(r.points[0].weight, 0.5);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Sweep, TwoSensorExact, ::testing::Combine(::testing::Range(0, 3), ::testing::Range(0, 4)));

TEST(TwoSensor, BothMirrorPointsWhenNothingResolvesThem) {
  const Vec3 v = Vec3::UnitX();
  const Rig rig = make_rig(0, v);
  ProjectionOptions opt;
  opt.fov_azimuth_deg = 180.0;
  opt.fov_elevation_deg = 90.0;
  const Vec3 t = rig.p_a() + Vec3(1.2, 1.5, 0.4);
  const TwoSensorResult r =
      intersect_two_sensors(detection_of(t, rig.p_a(), rig.q_a(), v), detection_of(t, rig.p_b(), rig.q_b(), v), opt);
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_TRUE(r.ambiguous());
  const Vec3 m = v.cross(rig.p_b() - rig.p_a()).normalized();
  EXPECT_LT(nearest(r, t), 1e-9);
  EXPECT_LT(nearest(r, t - 2.0 * (t - rig.p_a()).dot(m) * m), 1e-9);
  EXPECT_DOUBLE_EQ(r.points[0].weight, 0.5);
  EXPECT_DOUBLE_EQ(r.points[1].weight, 0.5);

  opt.fov_azimuth_deg = 80.0;  // left-looking radars cannot see the mirror on the right
  const TwoSensorResult f =
      intersect_two_sensors(detection_of(t, rig.p_a(), rig.q_a(), v), detection_of(t, rig.p_b(), rig.q_b(), v), opt);
  ASSERT_EQ(f.points.size(), 1u);
  EXPECT_LT(nearest(f, t), 1e-9);
  EXPECT_DOUBLE_EQ(f.points[0].weight, 1.0);
}

TEST(TwoSensor, GroundAndDoaResolveTheMirror) {
  const Vec3 v = Vec3::UnitX();
  ProjectionOptions opt;
  opt.fov_azimuth_deg = 180.0;
  opt.fov_elevation_deg = 90.0;
  // Side by side at 0.3 m: the mirror plane is horizontal, the target's mirror is underground.
  const Vec3 pa(0, 0.2, 0.3), pb(0, -0.2, 0.3), t(1.5, 0.5, 0.9);
  const Eigen::Quaterniond fwd = Eigen::Quaterniond::Identity();
  const Detection da = detection_of(t, pa, fwd, v), db = detection_of(t, pb, fwd, v);
  EXPECT_EQ(intersect_two_sensors(da, db, opt).points.size(), 2u);
  opt.ground_constraint = true;
  const TwoSensorResult g = intersect_two_sensors(da, db, opt);
  ASSERT_EQ(g.points.size(), 1u);
  EXPECT_LT(nearest(g, t), 1e-9);
  opt.ground_z_m = 1.0;  // both below this ground
  EXPECT_EQ(intersect_two_sensors(da, db, opt).reject, TwoSensorReject::BelowGround);
  opt.ground_constraint = false;

  // Elevation DOA (three receivers) on radar a: the mirror is below the horizon, the target above.
  const Vec3 la = t - pa;
  const double el_a = std::atan2(la.z(), la.head<2>().norm());
  const TwoSensorResult e = intersect_two_sensors(da, db, opt, {std::nullopt, el_a});
  ASSERT_EQ(e.points.size(), 1u);
  EXPECT_LT(nearest(e, t), 1e-9);

  // Stacked forward radars: the mirror plane is vertical, azimuth DOA tells left from right.
  const Vec3 sa(0, 0, 0.5), sb(0, 0, 1.0), t2(2.0, 0.8, 0.6);
  const Detection ea = detection_of(t2, sa, fwd, v), eb = detection_of(t2, sb, fwd, v);
  const double az_a = std::atan2((t2 - sa).y(), (t2 - sa).x());
  const TwoSensorResult z = intersect_two_sensors(ea, eb, opt, {az_a, std::nullopt});
  ASSERT_EQ(z.points.size(), 1u);
  EXPECT_LT(nearest(z, t2), 1e-9);
  EXPECT_EQ(intersect_two_sensors(ea, eb, opt, {80.0 * kDeg, std::nullopt}).reject, TwoSensorReject::DoaMismatch);
}

TEST(TwoSensor, NoiseKeepsTheErrorWithinTheStatedBound) {
  // Stacked left-looking radars 0.6 m apart (mirror resolved by the FOV); range noise 3 mm and
  // v_D / v_R noise 0.005 (1 sigma). Stated bound: median error <= 4 cm, 90 % <= 20 cm, and at
  // least 90 % of the pairs intersect within the 0.05 m gap tolerance. (Measured over 1841
  // targets: 95 % accepted, median 2.6 cm, 90 % 11.5 cm; the tail is grazing intersections.)
  const Vec3 v = Vec3::UnitX();
  const Rig rig = make_rig(0, v);
  ProjectionOptions opt;
  opt.fov_elevation_deg = 60.0;
  std::mt19937_64 rng(42);
  std::normal_distribution<double> range_noise(0.0, 0.003), ratio_noise(0.0, 0.005);
  std::vector<double> errors;
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const Vec3 t = visible_target(rig, opt.fov_azimuth_deg, opt.fov_elevation_deg, rng);
    Detection a = detection_of(t, rig.p_a(), rig.q_a(), v), b = detection_of(t, rig.p_b(), rig.q_b(), v);
    for (Detection* d : {&a, &b}) {
      d->range_m += range_noise(rng);
      d->ratio = std::clamp(d->ratio + ratio_noise(rng), -1.0, 1.0);
    }
    const TwoSensorResult r = intersect_two_sensors(a, b, opt);
    if (r.reject == TwoSensorReject::None) errors.push_back(nearest(r, t));
  }
  ASSERT_GE(errors.size(), static_cast<std::size_t>(0.9 * n));
  std::sort(errors.begin(), errors.end());
  EXPECT_LE(errors[errors.size() / 2], 0.04);
  EXPECT_LE(errors[errors.size() * 9 / 10], 0.20);
}

TEST(TwoSensor, RotatingBodyUsesTheNumericIntersection) {
  // Yawing at 1 rad/s while moving 0.5 m/s: the lever arms give the radars different velocities.
  const Vec3 v_body(0.5, 0, 0), omega(0, 0, 1.0), arm_a(0.3, 0.3, 0.3), arm_b(-0.3, 0.3, -0.3);
  const Vec3 p(0, 0, 1.0);
  const Vec3 va = v_body + omega.cross(arm_a), vb = v_body + omega.cross(arm_b);
  const Eigen::Quaterniond left = mount_rotation(90, 0, 0);
  ProjectionOptions opt;
  opt.fov_elevation_deg = 60.0;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(-1.0, 3.0), uy(1.0, 3.0), uz(0.2, 2.0);
  int checked = 0;
  for (int i = 0; i < 30; ++i) {
    const Vec3 t(ux(rng), uy(rng), uz(rng));
    const Detection a = detection_of(t, p + arm_a, left, va), b = detection_of(t, p + arm_b, left, vb);
    if (!sees(left.conjugate() * (t - a.p_world_radar), 80, 60) ||
        !sees(left.conjugate() * (t - b.p_world_radar), 80, 60))
      continue;
    ASSERT_FALSE(parallel_circles(ring_circle(a), ring_circle(b)));
    const TwoSensorResult r = intersect_two_sensors(a, b, opt);
    ASSERT_EQ(r.reject, TwoSensorReject::None);
    EXPECT_LT(nearest(r, t), 1e-6);
    EXPECT_LT(r.gap_m, 1e-7);
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

TEST(TwoSensor, AssociationPairsTheTrueTargetsOneToOne) {
  const Vec3 v = Vec3::UnitX();
  const Rig rig = make_rig(0, v);
  std::vector<Vec3> targets;
  for (int i = 0; i < 6; ++i)
    targets.push_back(rig.p_a() + Vec3(-1.5 + 0.5 * i, 1.0 + 0.3 * (i % 3), 0.4 * ((i % 2) ? 1 : -1)));
  std::vector<Detection> a, b;
  for (const Vec3& t : targets) {
    a.push_back(detection_of(t, rig.p_a(), rig.q_a(), v));
    b.push_back(detection_of(t, rig.p_b(), rig.q_b(), v));
  }
  // Radar b also sees a clutter echo that matches nothing, and lists its detections reversed.
  b.push_back(detection_at(3.7, 20.0, rig.p_b(), rig.q_b(), v));
  std::reverse(b.begin(), b.end());
  const std::size_t nb = b.size();
  const auto pairs = associate_two_sensors(a, b, 0.05);
  ASSERT_EQ(pairs.size(), targets.size());
  std::vector<int> seen_b(nb, 0);
  for (const SensorPairing& p : pairs) {
    EXPECT_EQ(p.index_b, nb - 1 - p.index_a);  // the reversed list, clutter first
    EXPECT_LT(p.gap_m, 1e-9);
    EXPECT_EQ(seen_b[p.index_b]++, 0);
  }
  const TwoSensorResult unrelated = intersect_two_sensors(a[0], b[0], ProjectionOptions{});
  EXPECT_EQ(unrelated.reject, TwoSensorReject::NoIntersection);
  EXPECT_GT(unrelated.gap_m, 0.05);
}

}  // namespace
}  // namespace omni
