// Quality figures of a slice against synthetic ground truth (a can and a wall).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <optional>

#include "octo_server/eval/quality.hpp"

namespace omni {
namespace {

constexpr double kRes = 0.05;
constexpr double kRange = 3.0;
constexpr double kFov = 60.0;

// 80 x 80 free cells over x in [-2, 2], y in [-1, 3].
SliceGrid free_grid() {
  SliceGrid g;
  g.resolution_m = kRes;
  g.origin_x_m = -2.0;
  g.origin_y_m = -1.0;
  g.width = 80;
  g.height = 80;
  g.cells.assign(80 * 80, SliceGrid::kFree);
  return g;
}

void occupy(SliceGrid& g, const Vec2& p) {
  const int ix = static_cast<int>(std::floor((p.x() - g.origin_x_m) / g.resolution_m));
  const int iy = static_cast<int>(std::floor((p.y() - g.origin_y_m) / g.resolution_m));
  ASSERT_GE(ix, 0);
  ASSERT_LT(ix, g.width);
  ASSERT_GE(iy, 0);
  ASSERT_LT(iy, g.height);
  g.cells[static_cast<std::size_t>(iy * g.width + ix)] = SliceGrid::kOccupied;
}

// Radar driving along x at y = 0 and looking at +y; a can at (0, 0.8) and a wall at y = 2.
GroundTruth scene() {
  GroundTruth t;
  TruthObject can;
  can.name = "can";
  can.kind = ObjectKind::Cylinder;
  can.center_xy = {0.0, 0.8};
  can.radius_m = 0.1;
  TruthObject wall;
  wall.name = "wall";
  wall.kind = ObjectKind::Wall;
  wall.a_xy = {-1.5, 2.0};
  wall.b_xy = {1.5, 2.0};
  t.objects = {can, wall};
  for (int deg = -150; deg <= -30; deg += 2) {
    const double a = deg * std::numbers::pi / 180.0;
    t.seen_surface_xy.push_back(can.center_xy + can.radius_m * Vec2(std::cos(a), std::sin(a)));
  }
  for (int i = -100; i <= 100; ++i) t.seen_surface_xy.push_back({0.01 * i, 2.0});
  t.surface_cell_m = 0.01;
  for (int i = -100; i <= 100; ++i) {
    Iso3 pose = Iso3::Identity();
    pose.translation() = Vec3(0.01 * i, 0.0, 0.2);
    pose.linear() = Eigen::AngleAxisd(std::numbers::pi / 2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    t.radar_path.push_back(pose);
  }
  return t;
}

SliceGrid perfect_map(const GroundTruth& t, const Vec2& shift = Vec2::Zero()) {
  SliceGrid g = free_grid();
  for (const Vec2& p : t.seen_surface_xy) occupy(g, p + shift);
  return g;
}

const ObjectQuality& object(const Quality& q, const std::string& name) {
  for (const ObjectQuality& o : q.objects) {
    if (o.name == name) return o;
  }
  throw std::runtime_error("no object " + name);
}

void expect_no_nan(const nlohmann::json& j) {
  if (j.is_number()) {
    EXPECT_TRUE(std::isfinite(j.get<double>())) << j;
  }
  if (j.is_null()) ADD_FAILURE() << "null (NaN) in the report";
  if (j.is_structured()) {
    for (const auto& item : j) expect_no_nan(item);
  }
}

TEST(Quality, PerfectMapScoresOne) {
  const GroundTruth t = scene();
  const Quality q = evaluate_quality(perfect_map(t), t, kRange, kFov);
  EXPECT_GT(q.n_mapped_cells, 40);
  EXPECT_EQ(q.n_mapped_cells, q.n_truth_cells);
  EXPECT_DOUBLE_EQ(q.precision, 1.0);
  EXPECT_DOUBLE_EQ(q.recall, 1.0);
  EXPECT_DOUBLE_EQ(q.f1, 1.0);
  EXPECT_NEAR(q.chamfer_m, 0.0, 1e-12);
  ASSERT_EQ(q.objects.size(), 2u);
  const ObjectQuality& can = object(q, "can");
  EXPECT_TRUE(can.found);
  EXPECT_GE(can.position_error_m, 0.0);
  EXPECT_LT(can.position_error_m, kRes);  // the near arc's centroid sits inside the can
  EXPECT_EQ(can.wall_recall, -1.0);
  const ObjectQuality& wall = object(q, "wall");
  EXPECT_TRUE(wall.found);
  EXPECT_DOUBLE_EQ(wall.wall_recall, 1.0);
  EXPECT_LT(wall.position_error_m, kRes);
  const nlohmann::json j = q.to_json();
  EXPECT_EQ(j["objects"][1]["kind"], "wall");
  EXPECT_DOUBLE_EQ(j["objects"][1]["wall_recall"].get<double>(), 1.0);
  EXPECT_FALSE(j["objects"][0].contains("wall_recall"));
  // Every object counts its truth cells (all of them are in view here), in the report too.
  EXPECT_GT(can.n_truth_cells, 0);
  EXPECT_GT(wall.n_truth_cells, can.n_truth_cells);
  EXPECT_EQ(can.n_truth_cells + wall.n_truth_cells, q.n_truth_cells);
  EXPECT_EQ(j["objects"][0]["n_truth_cells"].get<int>(), can.n_truth_cells);
  expect_no_nan(j);
}

TEST(Quality, ShiftedMapScoresLower) {
  const GroundTruth t = scene();
  const Quality q = evaluate_quality(perfect_map(t, {0.0, 0.15}), t, kRange, kFov);
  EXPECT_LT(q.precision, 0.5);
  EXPECT_LT(q.recall, 0.5);
  EXPECT_GT(q.chamfer_m, 0.1);
  EXPECT_FALSE(object(q, "wall").found);
  EXPECT_EQ(object(q, "wall").position_error_m, -1.0);
}

TEST(Quality, EmptyMapHasNoNan) {
  const GroundTruth t = scene();
  const Quality q = evaluate_quality(free_grid(), t, kRange, kFov);
  EXPECT_EQ(q.n_mapped_cells, 0);
  EXPECT_GT(q.n_truth_cells, 0);
  EXPECT_EQ(q.precision, 0.0);
  EXPECT_EQ(q.recall, 0.0);
  EXPECT_EQ(q.f1, 0.0);
  EXPECT_EQ(q.chamfer_m, -1.0);
  for (const ObjectQuality& o : q.objects) {
    EXPECT_FALSE(o.found) << o.name;
    EXPECT_EQ(o.position_error_m, -1.0) << o.name;
  }
  expect_no_nan(q.to_json());
  SliceGrid empty;
  empty.resolution_m = kRes;
  expect_no_nan(evaluate_quality(empty, t, kRange, kFov).to_json());
}

TEST(Quality, CellsOutsideTheObservedRegionAreIgnored) {
  GroundTruth t = scene();
  const Quality base = evaluate_quality(perfect_map(t), t, kRange, kFov);
  SliceGrid g = perfect_map(t);
  for (int i = 0; i < 20; ++i) occupy(g, {-0.5 + 0.05 * i, -0.5});  // behind the radar
  occupy(g, {-1.9, 0.3});                                           // beside the field of view
  t.seen_surface_xy.push_back({0.3, -0.7});                         // behind: never seen
  const Quality q = evaluate_quality(g, t, kRange, kFov);
  EXPECT_EQ(q.n_mapped_cells, base.n_mapped_cells);
  EXPECT_EQ(q.n_truth_cells, base.n_truth_cells);
  EXPECT_DOUBLE_EQ(q.precision, 1.0);
  EXPECT_DOUBLE_EQ(q.recall, 1.0);
  // A wider view takes them in and they count against precision.
  const Quality wide = evaluate_quality(g, t, kRange, 180.0);
  EXPECT_GT(wide.n_mapped_cells, base.n_mapped_cells);
  EXPECT_LT(wide.precision, 1.0);
}

TEST(Quality, ChamferAndPointObject) {
  GroundTruth t;
  TruthObject post;
  post.name = "post";
  post.kind = ObjectKind::Point;
  post.center_xy = {0.025, 1.025};  // a cell centre
  t.objects = {post};
  t.seen_surface_xy = {post.center_xy};
  t.radar_path = {Iso3::Identity()};
  SliceGrid g = free_grid();
  occupy(g, {0.025 + 3 * kRes, 1.025});  // three cells to the side: not within one cell
  Quality q = evaluate_quality(g, t, kRange, 180.0);
  EXPECT_NEAR(q.chamfer_m, 3 * kRes, 1e-9);
  EXPECT_EQ(q.precision, 0.0);
  EXPECT_EQ(q.recall, 0.0);
  EXPECT_FALSE(q.objects[0].found);
  occupy(g, {0.025 + kRes, 1.025});  // a neighbour: recalled, precise, found
  q = evaluate_quality(g, t, kRange, 180.0);
  EXPECT_DOUBLE_EQ(q.recall, 1.0);
  EXPECT_DOUBLE_EQ(q.precision, 0.5);
  EXPECT_TRUE(q.objects[0].found);
  EXPECT_NEAR(q.objects[0].position_error_m, 2 * kRes, 1e-9);  // centroid of both cells
  EXPECT_NEAR(q.chamfer_m, 0.5 * (0.5 * (3 + 1) * kRes + kRes), 1e-9);
}

TEST(Quality, TruthBeyondTheSliceCountsAsMissed) {
  GroundTruth t = scene();
  const SliceGrid g = perfect_map(t);
  const int base_truth = evaluate_quality(g, t, kRange, kFov).n_truth_cells;
  t.seen_surface_xy.push_back({2.5, 1.0});  // in view, right of the slice's extent
  const Quality q = evaluate_quality(g, t, kRange, kFov);
  EXPECT_EQ(q.n_truth_cells, base_truth + 1);
  EXPECT_LT(q.recall, 1.0);
}

TEST(Quality, RejectsBadArguments) {
  const GroundTruth t = scene();
  EXPECT_THROW(evaluate_quality(SliceGrid{}, t, kRange, kFov), std::invalid_argument);
  EXPECT_THROW(evaluate_quality(free_grid(), t, 0.0, kFov), std::invalid_argument);
  EXPECT_THROW(evaluate_quality(free_grid(), t, kRange, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace omni

namespace omni {
namespace {

// Cells exactly 1.5 res from a wall that lies on a cell boundary, and truth points on that
// boundary: the score must not depend on how far the slice extends (its origin's rounding).
TEST(Quality, TiesAtTheToleranceScoreTheSameForEveryGridOrigin) {
  const GroundTruth t = scene();
  std::optional<Quality> first;
  for (int extra : {0, 1, 7, 33, 118, 141}) {
    SliceGrid g;
    g.resolution_m = kRes;
    g.origin_x_m = -2.0 - extra * kRes;
    g.origin_y_m = -1.0 - extra * kRes;
    g.width = 80 + 2 * extra;
    g.height = 80 + 2 * extra;
    g.cells.assign(static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height), SliceGrid::kFree);
    const int iy = extra + 61;  // centre y = 2.075: 1.5 res behind the wall at y = 2
    for (int ix = extra + 20; ix < extra + 60; ++ix)
      g.cells[static_cast<std::size_t>(iy * g.width + ix)] = SliceGrid::kOccupied;
    const Quality q = evaluate_quality(g, t, kRange, kFov);
    EXPECT_DOUBLE_EQ(q.precision, 1.0) << "extra " << extra;
    if (!first) {
      first = q;
      continue;
    }
    EXPECT_EQ(q.n_mapped_cells, first->n_mapped_cells) << "extra " << extra;
    EXPECT_EQ(q.n_truth_cells, first->n_truth_cells) << "extra " << extra;
    EXPECT_DOUBLE_EQ(q.recall, first->recall) << "extra " << extra;
  }
}

}  // namespace
}  // namespace omni
