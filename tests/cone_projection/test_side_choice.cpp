// Side of the path from the DOA, for straight, squinted and inverted mounts.
#include <gtest/gtest.h>

#include <cmath>

#include "cone_projection/side_choice.hpp"

namespace omni {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A target at `bearing_deg` (world, CCW) seen from a radar moving along +x whose boresight is
// yawed by `mount_yaw_deg` (and rolled 180 deg when inverted).
Detection seen(double bearing_deg, double mount_yaw_deg, bool inverted) {
  Detection d;
  d.v_dir_world = Vec3::UnitX();
  d.ratio = std::cos(std::abs(bearing_deg) * kDeg);
  const Eigen::Quaterniond q(Eigen::AngleAxisd(mount_yaw_deg * kDeg, Vec3::UnitZ()) *
                             Eigen::AngleAxisd(inverted ? M_PI : 0.0, Vec3::UnitX()));
  d.q_world_radar = q;
  // DOA in the sensor frame: the bearing relative to the boresight, sign flipped by the roll.
  const double theta = (bearing_deg - mount_yaw_deg) * kDeg;
  d.doa_theta_rad = inverted ? -theta : theta;
  return d;
}

TEST(SideChoice, ForwardMount) {
  EXPECT_EQ(choose_side(seen(30.0, 0.0, false), 5.0), PathSide::Left);
  EXPECT_EQ(choose_side(seen(-30.0, 0.0, false), 5.0), PathSide::Right);
}

TEST(SideChoice, InvertedMountNegatesTheDoa) {
  EXPECT_EQ(choose_side(seen(30.0, 0.0, true), 5.0), PathSide::Left);
  EXPECT_EQ(choose_side(seen(-45.0, 0.0, true), 5.0), PathSide::Right);
  // The same raw DOA value read without the roll would give the other side.
  Detection d = seen(30.0, 0.0, true);
  d.q_world_radar = Eigen::Quaterniond::Identity();
  EXPECT_EQ(choose_side(d, 5.0), PathSide::Right);
}

TEST(SideChoice, SquintedMount) {
  // Boresight 40 deg left of the travel: a target at -20 deg is seen at theta = -60 deg.
  EXPECT_EQ(choose_side(seen(-20.0, 40.0, false), 5.0), PathSide::Right);
  EXPECT_EQ(choose_side(seen(70.0, 40.0, false), 5.0), PathSide::Left);
}

TEST(SideChoice, UnknownWithoutDoaOrOnThePath) {
  Detection d = seen(30.0, 0.0, false);
  d.doa_theta_rad.reset();
  EXPECT_EQ(choose_side(d, 5.0), PathSide::Unknown);
  EXPECT_EQ(choose_side(seen(1.0, 0.0, false), 5.0), PathSide::Unknown);  // mirrors 2 deg apart
}

TEST(SideChoice, TrackEvidenceGrowsWithSnrCoherenceAndAngle) {
  SideEvidenceModel m;
  m.window_points = 7;
  m.max_abs = 100.0;
  auto llr = [&](double bearing_deg, double snr_db, double coherence, double mount_yaw_deg = 0.0) {
    Detection d = seen(bearing_deg, mount_yaw_deg, false);
    d.snr_db = snr_db;
    d.doa_coherence = coherence;
    return side_log_likelihood_ratio(d, m);
  };
  EXPECT_GT(llr(10.0, 30.0, 0.95), 0.0);       // left
  EXPECT_LT(llr(-10.0, 30.0, 0.95), 0.0);      // right
  EXPECT_GT(llr(10.0, 30.0, 0.95, 8.0), 0.0);  // squinted mount: the candidates, not the sign of theta
  EXPECT_NEAR(llr(10.0, 30.0, 0.95), -llr(-10.0, 30.0, 0.95), 1e-9);
  EXPECT_GT(llr(10.0, 30.0, 0.99), llr(10.0, 12.0, 0.99));  // weaker echo: less evidence
  EXPECT_GT(llr(10.0, 30.0, 0.95), llr(10.0, 30.0, 0.6));   // less coherent phase: less evidence
  EXPECT_GT(llr(10.0, 30.0, 0.95), llr(2.0, 30.0, 0.95));   // mirrors close together: less evidence
  Detection none = seen(10.0, 0.0, false);
  none.doa_theta_rad.reset();
  EXPECT_EQ(side_log_likelihood_ratio(none, m), 0.0);
  Detection other = seen(10.0, 0.0, false);
  other.doa_theta_rad = 40.0 * kDeg;  // 30 deg from both candidates: another echo's DOA
  other.snr_db = 30.0;
  other.doa_coherence = 0.95;
  EXPECT_EQ(side_log_likelihood_ratio(other, m), 0.0);
  m.max_abs = 0.5;
  EXPECT_EQ(llr(30.0, 40.0, 0.99), 0.5);  // one detection never decides a track alone
}

}  // namespace
}  // namespace omni
