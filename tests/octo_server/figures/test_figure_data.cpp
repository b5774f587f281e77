// Figure data: the bounded mileage raster, the PREFIX_figdata.cbor round trip and its errors,
// gnuplot discovery (the --figures / radar_plot command lines: tests/e2e/test_figures_cli.cpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <limits>

#include "octo_server/figures/gnuplot.hpp"
#include "octo_server/figures/plots.hpp"
#include "octo_server/figures/raster.hpp"
#include "support/figure_test_util.hpp"

namespace omni {
namespace {

namespace fs = std::filesystem;
const std::string kRoot = OMNI_SOURCE_DIR;

TEST(MileageRaster, MeansPerCellAndNaNWhereEmpty) {
  MileageRaster r(2, 4, 0.02, 0.01, 100);
  const int row = r.row_of(0.031);
  EXPECT_EQ(row, 1);
  r.add(0, row, 2, 1.0f);
  r.add(0, row, 2, 3.0f);
  r.add(1, row, 3, -0.5f);
  r.add(0, row, 9, 5.0f);                                    // outside: ignored
  r.add(0, row, 1, std::numeric_limits<float>::infinity());  // not finite: ignored
  const auto m0 = r.means(0), m1 = r.means(1);
  ASSERT_EQ(m0.size(), 8u);
  EXPECT_FLOAT_EQ(m0[4 + 2], 2.0f);
  EXPECT_FLOAT_EQ(m1[4 + 3], -0.5f);
  EXPECT_TRUE(std::isnan(m0[4 + 1]));
  EXPECT_TRUE(std::isnan(m0[0]));
}

TEST(MileageRaster, MergesRowPairsToStayBounded) {
  MileageRaster r(1, 1, 1.0, 1.0, 4);
  for (int i = 0; i < 4; ++i) r.add(0, r.row_of(i + 0.5), 0, static_cast<float>(i));  // rows 0..3
  EXPECT_EQ(r.rows(), 4);
  const int row = r.row_of(4.5);  // needs a 5th row: pairs merge, rows are 2 m now
  EXPECT_DOUBLE_EQ(r.row_m(), 2.0);
  EXPECT_EQ(row, 2);
  r.add(0, row, 0, 10.0f);
  const auto m = r.means(0);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_FLOAT_EQ(m[0], 0.5f);  // mean of 0 and 1
  EXPECT_FLOAT_EQ(m[1], 2.5f);  // mean of 2 and 3
  EXPECT_FLOAT_EQ(m[2], 10.0f);
  EXPECT_EQ(r.row_of(1000.0), 3);  // far jump: merges until it fits, rows stay below 4
  EXPECT_LT(r.rows(), 5);
}

// A small hand-made data set touching every field.
FigureData sample_data() {
  FigureData d;
  d.run_name = "sample's run";
  d.source = "sim:x.yaml";
  d.d_mute_m = 0.3;
  d.grid = {3, 4, 0.02, 0.5};
  const float nan = std::numeric_limits<float>::quiet_NaN();
  d.energy_v = {nan, 0.1f, 0.2f, 0.3f, 0.01f, 0.02f, 0.03f, 0.04f, 1.0f, 2.0f, 3.0f, 4.0f};
  d.ratio = {nan, nan, 0.5f, nan, nan, -0.5f, nan, nan, nan, nan, nan, 1.0f};
  d.doa_deg = {nan, nan, 10.0f, nan, nan, -60.0f, nan, nan, nan, nan, nan, 60.0f};
  d.path_xy = {{0.0, 0.1}, {0.5, 0.1}, {1.0, 0.12}};
  d.slice.resolution_m = 0.5;
  d.slice.origin_x_m = -0.25;
  d.slice.origin_y_m = 0.5;
  d.slice.width = 3;
  d.slice.height = 2;
  d.slice.cells = {-1, 0, 100, 0, 100, -1};
  d.occupied = {{2, 0, 0.5f}, {1, 1, 0.05f}};
  TruthObject can;
  can.name = "can";
  can.kind = ObjectKind::Cylinder;
  can.material = "metal";
  can.center_xy = {0.8, 0.8};
  can.radius_m = 0.05;
  TruthObject wall;
  wall.kind = ObjectKind::Wall;
  wall.a_xy = {-0.5, 1.5};
  wall.b_xy = {1.5, 1.5};
  d.truth = std::vector<TruthObject>{can, wall};
  return d;
}

bool same_floats(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i] || (std::isnan(a[i]) && std::isnan(b[i])))) return false;
  return true;
}

class FigureFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("omni_figdata_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(FigureFiles, DataRoundTripsThroughCbor) {
  const FigureData d = sample_data();
  const fs::path p = figure_data_path((dir_ / "r").string());
  EXPECT_EQ(p.filename(), "r_figdata.cbor");
  save_figure_data(d, p);
  const FigureData b = load_figure_data(p);
  EXPECT_EQ(b.run_name, d.run_name);
  EXPECT_EQ(b.source, d.source);
  EXPECT_EQ(b.grid.n_rows, 3);
  EXPECT_EQ(b.grid.n_bins, 4);
  EXPECT_DOUBLE_EQ(b.grid.row_m, 0.02);
  EXPECT_TRUE(same_floats(b.energy_v, d.energy_v));
  EXPECT_TRUE(same_floats(b.ratio, d.ratio));
  EXPECT_TRUE(same_floats(b.doa_deg, d.doa_deg));
  ASSERT_EQ(b.path_xy.size(), 3u);
  EXPECT_EQ(b.path_xy[2], d.path_xy[2]);
  EXPECT_EQ(b.slice.cells, d.slice.cells);
  EXPECT_DOUBLE_EQ(b.slice.origin_x_m, -0.25);
  ASSERT_EQ(b.occupied.size(), 2u);
  EXPECT_EQ(b.occupied[1].iy, 1);
  EXPECT_FLOAT_EQ(b.occupied[1].intensity_v, 0.05f);
  ASSERT_TRUE(b.truth);
  ASSERT_EQ(b.truth->size(), 2u);
  EXPECT_EQ((*b.truth)[0].kind, ObjectKind::Cylinder);
  EXPECT_EQ((*b.truth)[1].b_xy, d.truth->at(1).b_xy);
}

TEST_F(FigureFiles, BadDataFilesNameTheFileAndKey) {
  const fs::path p = dir_ / "bad_figdata.cbor";
  std::ofstream(p) << "not cbor at all";
  try {
    load_figure_data(p);
    FAIL() << "no error";
  } catch (const FigureDataError& e) {
    EXPECT_NE(std::string(e.what()).find("bad_figdata.cbor"), std::string::npos) << e.what();
  }
  FigureData d = sample_data();
  d.ratio.pop_back();
  try {
    save_figure_data(d, dir_ / "x_figdata.cbor");
    FAIL() << "no error";
  } catch (const FigureDataError& e) {
    EXPECT_NE(std::string(e.what()).find("ratio"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir_ / "x_figdata.cbor"));
  EXPECT_THROW(load_figure_data(dir_ / "missing_figdata.cbor"), FigureDataError);
}

TEST(Gnuplot, MissingGnuplotIsAClearError) {
  try {
    find_gnuplot("/nonexistent/bin:/also/missing");
    FAIL() << "no error";
  } catch (const GnuplotError& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot-nox"), std::string::npos) << e.what();
  }
  EXPECT_EQ(gnuplot_quote("it's"), "'it''s'");
}

TEST_F(FigureFiles, SmallAndEmptyDataStillDrawEveryFigure) {
  const fs::path gnuplot = find_gnuplot();
  const std::string small = (dir_ / "small").string(), empty = (dir_ / "empty").string();
  const FigureData sample = sample_data();
  draw_all_figures(sample, small, gnuplot);
  const FigureData none = [] {
    FigureData d;
    d.run_name = "empty";
    return d;
  }();
  draw_all_figures(none, empty, gnuplot);
  for (FigureKind kind : kAllFigures) {
    for (const FigureData* d : {&sample, &none}) {
      const std::string& prefix = d == &none ? empty : small;
      const test::Image img = test::read_png(figure_path(prefix, kind));
      const FigureLayout l = kind == FigureKind::Map ? map_layout(*d) : raster_layout(*d);
      EXPECT_EQ(img.width, l.width_px) << prefix << " " << figure_name(kind);
      EXPECT_EQ(img.height, l.height_px) << prefix << " " << figure_name(kind);
    }
  }
}

}  // namespace
}  // namespace omni
