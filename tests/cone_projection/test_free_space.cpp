// Free space: stencils never touch voxels outside the FOV or beyond their bin's range; peaks
// keep their bins; the stencil covers the arc's voxels.
#include <gtest/gtest.h>

#include <random>
#include <set>
#include <tuple>

#include "cone_projection/free_space.hpp"
#include "support/cone_geometry_fixtures.hpp"

namespace omni {
namespace {

using namespace testing_geo;

constexpr double kBin = 0.0214;
constexpr int kBins = 187;  // up to 4 m

Iso3 pose(const Vec3& p, const Eigen::Quaterniond& q) {
  Iso3 T = Iso3::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = p;
  return T;
}

// Only bin k free.
std::vector<bool> only_free(int k) {
  std::vector<bool> occ(kBins, true);
  occ[static_cast<std::size_t>(k)] = false;
  return occ;
}

using Params = std::tuple<int, double, int>;  // shape, resolution, pose
class FreeSpaceStencilBounds : public ::testing::TestWithParam<Params> {};

const Eigen::Quaterniond kPoses[] = {mount_rotation(90, 0, 0), mount_rotation(0, 0, 0), mount_rotation(-37, 20, 0),
                                     mount_rotation(160, -10, 0, true)};

TEST_P(FreeSpaceStencilBounds, NeverOutsideTheFovOrBeyondTheBin) {
  const auto [shape_index, res, pose_index] = GetParam();
  const auto shape = shape_index == 0 ? FreeSpaceShape::Arc2d : FreeSpaceShape::Shell3d;
  const double fov_az = 80.0, fov_el = 15.0;
  const double step = shape == FreeSpaceShape::Arc2d ? 0.5 : 2.0;
  const FreeSpaceStencil s = build_free_space_stencil(shape, res, kBin, kBins, 0.30, fov_az, fov_el, step);
  EXPECT_EQ(s.first_bin, 15);  // ceil(0.30 / 0.0214)
  const Vec3 p(0.37, -1.21, 0.83);
  const Iso3 T = pose(p, kPoses[pose_index]);
  const Vec3 b = T.linear() * Vec3::UnitX();
  const double yaw = std::atan2(b.y(), b.x());
  for (const int k : {15, 40, 100, 186}) {
    const double r = k * kBin;
    const auto misses = free_space_misses(s, T, only_free(k), 0.3);
    ASSERT_FALSE(misses.empty()) << "bin " << k;
    for (std::size_t i = 0; i < misses.size(); ++i) {
      EXPECT_DOUBLE_EQ(misses[i].weight, 0.3);
      if (i > 0) {
        EXPECT_LT(misses[i - 1].key, misses[i].key);
      }
      const Vec3 delta = voxel_centre(misses[i].key, res) - p;
      if (shape == FreeSpaceShape::Arc2d) {
        const Vec3 h(delta.x(), delta.y(), 0.0);
        EXPECT_LE(h.norm(), r + 0.5 * res + 1e-12);
        const double az = std::remainder(std::atan2(h.y(), h.x()) - yaw, 2.0 * M_PI);
        EXPECT_LE(std::abs(az), fov_az * kDeg + 1e-12);
        EXPECT_LE(std::abs(delta.z()), 0.5 * res + 1e-12);  // the radar's own voxel layer
      } else {
        EXPECT_LE(delta.norm(), r + 0.5 * res + 1e-12);
        EXPECT_TRUE(sees(T.linear().transpose() * delta, fov_az, fov_el)) << delta.transpose();
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Sweep, FreeSpaceStencilBounds,
                         ::testing::Combine(::testing::Values(0, 1), ::testing::Values(0.02, 0.05),
                                            ::testing::Range(0, 4)));

TEST(FreeSpace, OccupiedBinsEmitNothingAndStencilSizeIsBounded) {
  const FreeSpaceStencil s = build_free_space_stencil(FreeSpaceShape::Arc2d, 0.02, kBin, kBins, 0.3, 80.0, 15.0, 0.5);
  const Iso3 T = pose(Vec3::Zero(), mount_rotation(90, 0, 0));
  EXPECT_TRUE(free_space_misses(s, T, std::vector<bool>(kBins, true), 1.0).empty());
  EXPECT_TRUE(free_space_misses(s, T, std::vector<bool>(10, false), 1.0).empty());  // line shorter than first_bin
  // Per bin: ceil(2 * fov * r / step) + 1 samples.
  for (int k = s.first_bin; k < s.n_bins; ++k) {
    const std::size_t n = s.bin_begin[static_cast<std::size_t>(k - s.first_bin + 1)] -
                          s.bin_begin[static_cast<std::size_t>(k - s.first_bin)];
    EXPECT_EQ(n, static_cast<std::size_t>(std::ceil(2.0 * 80.0 * kDeg * k * kBin / 0.01)) + 1);
  }
  const Iso3 up = pose(Vec3::Zero(), mount_rotation(0, -90, 0));  // boresight vertical: no 2D arc
  EXPECT_TRUE(free_space_misses(s, up, std::vector<bool>(kBins, false), 1.0).empty());
}

TEST(FreeSpace, ArcStencilCoversTheVoxelsOfTheArc) {
  // Dense reference: the arc sampled at res / 50 with the same centre filter.
  const double res = 0.03, fov = 70.0;
  const FreeSpaceStencil s = build_free_space_stencil(FreeSpaceShape::Arc2d, res, kBin, kBins, 0.3, fov, 15.0, 0.5);
  const Vec3 p(0.11, 0.52, 0.4);
  const Iso3 T = pose(p, mount_rotation(25, 0, 0));
  for (const int k : {20, 90, 180}) {
    const double r = k * kBin;
    std::set<VoxelKey> stencil_keys;
    for (const auto& m : free_space_misses(s, T, only_free(k), 1.0)) stencil_keys.insert(m.key);
    std::set<VoxelKey> dense;
    const int n = static_cast<int>(std::ceil(2.0 * fov * kDeg * r / (res / 50.0)));
    for (int i = 0; i <= n; ++i) {
      const double a = (-fov + 2.0 * fov * i / n + 25.0) * kDeg;
      const VoxelKey key = voxel_key(p + r * Vec3(std::cos(a), std::sin(a), 0.0), res);
      const Vec3 d = voxel_centre(key, res) - p;
      const double h = std::hypot(d.x(), d.y());
      if (h <= r + 0.5 * res &&
          std::abs(std::remainder(std::atan2(d.y(), d.x()) - 25.0 * kDeg, 2 * M_PI)) <= fov * kDeg) {
        dense.insert(key);
      }
    }
    std::size_t covered = 0;
    for (const VoxelKey& key : dense) covered += stencil_keys.count(key);
    // Samples half a voxel apart miss only voxels the arc clips at a corner.
    EXPECT_GE(static_cast<double>(covered), 0.9 * static_cast<double>(dense.size())) << "bin " << k;
    for (const VoxelKey& key : stencil_keys) {  // every stencil voxel is crossed by the arc
      const Vec3 d = voxel_centre(key, res) - p;
      EXPECT_LE(std::abs(std::hypot(d.x(), d.y()) - r), 0.5 * std::sqrt(2.0) * res + 1e-6) << "bin " << k;
    }
  }
}

TEST(FreeSpace, PeaksOccupyTheirFwhmPlusMargin) {
  Peak a;
  a.range_m = 1.0;
  a.fwhm_m = 0.05;
  Peak b;
  b.range_m = 3.0;
  b.fwhm_m = 0.02;
  const auto occ = occupied_bins({a, b}, kBins, kBin, 0.03);
  for (int k = 0; k < kBins; ++k) {
    const double r = k * kBin;
    const bool expected = std::abs(r - 1.0) <= 0.055 || std::abs(r - 3.0) <= 0.04;
    EXPECT_EQ(occ[static_cast<std::size_t>(k)], expected) << "bin " << k;
  }
}

TEST(FreeSpace, Side2dFreesOnlyTheMountedSide) {
  // Boresight 60 deg left of the velocity with an 80 deg FOV: the arc crosses the path line.
  const Vec3 v = Vec3::UnitX();
  const FreeSpaceStencil s = build_free_space_stencil(FreeSpaceShape::Arc2d, 0.02, kBin, kBins, 0.3, 80.0, 15.0, 0.5);
  const Iso3 T = pose(Vec3(0, 0, 0.2), mount_rotation(60, 0, 0));
  const auto normal = side_half_plane_normal(v, 1);
  ASSERT_TRUE(normal);
  const auto all = free_space_misses(s, T, std::vector<bool>(kBins, false), 1.0);
  const auto left = free_space_misses(s, T, std::vector<bool>(kBins, false), 1.0, normal);
  EXPECT_LT(left.size(), all.size());
  ASSERT_FALSE(left.empty());  // the mounted side is freed (the loop below must check something)
  for (const auto& m : left) EXPECT_GE((voxel_centre(m.key, 0.02) - T.translation()).dot(*normal), 0.0);
  EXPECT_FALSE(side_half_plane_normal(Vec3::UnitZ(), 1));
  EXPECT_FALSE(side_half_plane_normal(v, 0));
}

// The solid free region: a point is in it when its range lies within a run of free bins (+- half
// a voxel) and its direction in the window; a cube is Inside only when all its points are, Outside
// only when none is.
TEST(FreeSpace, ShellRegionClassifiesCubesAsTheirPoints) {
  const double res = 0.025;
  const FreeSpaceStencil s = build_free_space_stencil(FreeSpaceShape::Shell3d, res, kBin, kBins, 0.30, 80.0, 15.0, 4.0);
  std::vector<bool> occ(kBins, false);
  for (int k = 60; k < 70; ++k) occ[static_cast<std::size_t>(k)] = true;  // a peak: runs 15..59 and 70..186
  const Vec3 p(0.3, -0.2, 1.2);
  const Iso3 T = pose(p, mount_rotation(90, 8, 0));
  const FreeShellRegion region(s, T, occ);
  ASSERT_FALSE(region.empty());
  const auto in_region = [&](const Vec3& x) {
    const Vec3 d = T.linear().transpose() * (x - p);
    const double n = d.norm();
    const bool near_run = (n >= 15 * kBin - 0.5 * res && n <= 59 * kBin + 0.5 * res) ||
                          (n >= 70 * kBin - 0.5 * res && n <= 186 * kBin + 0.5 * res);
    return near_run && sees(d, 80.0, 15.0);
  };
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int counts[3] = {0, 0, 0};
  for (int i = 0; i < 4000; ++i) {
    const double half = (i % 4 == 0) ? 0.0 : 0.5 * res * ((1 << (i % 4 + 1)) - 1);  // 0, 1.5, 3.5, 7.5 voxels
    const Vec3 c = p + T.linear() * Vec3(0.6 + 2.0 * (u(rng) + 1.0), 4.0 * u(rng), 0.8 * u(rng));
    const auto part = region.classify(c, half);
    ++counts[static_cast<int>(part)];
    if (half == 0.0) {
      EXPECT_NE(part, FreeShellRegion::Part::Partial);
      EXPECT_EQ(part == FreeShellRegion::Part::Inside, in_region(c)) << c.transpose();
      continue;
    }
    for (int j = 0; j < 27; ++j) {  // the cube's corners, edge and face centres and centre
      const Vec3 x = c + half * Vec3(j % 3 - 1, (j / 3) % 3 - 1, j / 9 - 1);
      if (part == FreeShellRegion::Part::Inside) {
        EXPECT_TRUE(in_region(x)) << c.transpose() << " half " << half;
      }
      if (part == FreeShellRegion::Part::Outside) {
        EXPECT_FALSE(in_region(x)) << c.transpose() << " half " << half;
      }
    }
  }
  EXPECT_GT(counts[0], 100);
  EXPECT_GT(counts[1], 100);
  EXPECT_GT(counts[2], 100);
  EXPECT_TRUE(FreeShellRegion(s, T, std::vector<bool>(kBins, true)).empty());
  const FreeSpaceStencil arc = build_free_space_stencil(FreeSpaceShape::Arc2d, res, kBin, kBins, 0.30, 80.0, 15.0, 0.5);
  EXPECT_THROW(FreeShellRegion(arc, T, occ), std::invalid_argument);
}

TEST(FreeSpace, BadStencilArgumentsThrow) {
  EXPECT_THROW(build_free_space_stencil(FreeSpaceShape::Arc2d, 0.0, kBin, kBins, 0.3, 80, 15, 0.5),
               std::invalid_argument);
  EXPECT_THROW(build_free_space_stencil(FreeSpaceShape::Arc2d, 0.02, 0.0, kBins, 0.3, 80, 15, 0.5),
               std::invalid_argument);
  EXPECT_THROW(build_free_space_stencil(FreeSpaceShape::Shell3d, 0.02, kBin, -1, 0.3, 80, 15, 0.5),
               std::invalid_argument);
  EXPECT_THROW(build_free_space_stencil(FreeSpaceShape::Shell3d, 0.02, kBin, kBins, 0.3, 80, 15, 0.0),
               std::invalid_argument);
  EXPECT_THROW(build_free_space_stencil(FreeSpaceShape::Shell3d, 0.02, kBin, kBins, 0.3, 200, 15, 0.5),
               std::invalid_argument);
}

}  // namespace
}  // namespace omni
