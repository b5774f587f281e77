// The run figures of a simulated pass by one metal cylinder: every figure is a valid PNG of its
// stated size, and its pixels show what the data says (energy ridge at the reflector's range,
// Doppler and DOA signs flipping at the closest approach, map occupied where the truth is).
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "octo_server/config/loader.hpp"
#include "octo_server/figures/gnuplot.hpp"
#include "octo_server/figures/plots.hpp"
#include "octo_server/figures/recorder.hpp"
#include "octo_server/run/offline_run.hpp"
#include "octo_server/run/source_factory.hpp"
#include "support/figure_test_util.hpp"

namespace omni {
namespace {

namespace fs = std::filesystem;
using test::Image;

// The robot drives 3 m along +x; the default configuration mounts the radar 0.10 m left of the
// base centre, 0.20 m up, looking left. Closest approach: mileage 1.5 m, range 0.85 m.
const char* kScene = R"(name: one_cylinder
objects:
  - {type: cylinder, name: can, x: 1.5, y: 1.0, radius_m: 0.05, z_min_m: 0.0, z_max_m: 0.6, material: metal}
trajectory:
  start: {x: 0.0, y: 0.0, yaw_deg: 0.0}
  segments:
    - {type: straight, length_m: 3.0, speed_mps: 0.2}
)";
const Vec2 kCentre(1.5, 1.0);
constexpr double kRadius_m = 0.05;
constexpr double kRadarY_m = 0.10;

// Range from the radar (at mileage m along the path) to the cylinder's surface.
double expected_range_m(double mileage_m) {
  return std::hypot(kCentre.x() - mileage_m, kCentre.y() - kRadarY_m) - kRadius_m;
}

class OneReflectorFigures : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("omni_fig_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    std::ofstream(dir_ / "one_cylinder.yaml") << kScene;
    const AppConfig config = load_config(std::string(OMNI_SOURCE_DIR) + "/config/default.yaml",
                                         {"source.uri=sim:" + (dir_ / "one_cylinder.yaml").string()});
    auto source = open_source(config.source_uri, config);
    RadarMap map(config.map);
    FigureRecorder recorder(config, "one_cylinder", source->describe());
    RunControls controls;
    controls.observer = &recorder;
    const RunResult result = run_offline(config, *source, map, controls);
    data_ = new FigureData(recorder.finish(result.slice, map, source->truth()));
    lines_ = recorder.lines();
    detections_ = recorder.detections();
    unplaced_ = recorder.unplaced_detections() + recorder.skipped_lines();
    mapped_ = result.report["counts"]["mapped"].get<long>();
    prefix_ = (dir_ / "run").string();
    save_run_figures(*data_, prefix_, find_gnuplot());
  }
  static void TearDownTestSuite() {
    delete data_;
    fs::remove_all(dir_);
  }
  static Image figure(FigureKind kind) { return test::read_png(figure_path(prefix_, kind)); }

  static fs::path dir_;
  static std::string prefix_;
  static FigureData* data_;
  static long lines_, detections_, unplaced_, mapped_;
};
fs::path OneReflectorFigures::dir_;
std::string OneReflectorFigures::prefix_;
FigureData* OneReflectorFigures::data_ = nullptr;
long OneReflectorFigures::lines_ = 0, OneReflectorFigures::detections_ = 0, OneReflectorFigures::unplaced_ = 0,
     OneReflectorFigures::mapped_ = 0;

TEST_F(OneReflectorFigures, RecorderSawEveryLineAndPlacedEveryDetection) {
  // 3 m of travel in 2 cm bins: one raster row per line, none merged.
  EXPECT_NEAR(static_cast<double>(lines_), 150.0, 2.0);
  EXPECT_EQ(data_->grid.n_rows, lines_);
  EXPECT_DOUBLE_EQ(data_->grid.row_m, 0.02);
  EXPECT_GE(detections_, mapped_);
  EXPECT_GT(detections_, 100);
  EXPECT_EQ(unplaced_, 0);
  EXPECT_GT(data_->path_xy.size(), 100u);
  ASSERT_TRUE(data_->truth);
  EXPECT_EQ(data_->truth->size(), 1u);
}

TEST_F(OneReflectorFigures, EveryFigureIsAValidPngOfTheStatedSize) {
  for (FigureKind kind : kAllFigures) {
    const FigureLayout layout = kind == FigureKind::Map ? map_layout(*data_) : raster_layout(*data_);
    const fs::path path = figure_path(prefix_, kind);
    const auto [w, h] = test::png_header_size(path);
    EXPECT_EQ(w, layout.width_px) << path;
    EXPECT_EQ(h, layout.height_px) << path;
    const Image img = test::read_png(path);  // throws unless libpng decodes every row
    EXPECT_EQ(img.width, layout.width_px);
    // The plot area's left border is drawn where the layout says (within a pixel).
    const int y_mid = static_cast<int>(0.5 * (layout.py_of_y(layout.y_min) + layout.py_of_y(layout.y_max)));
    const int x_border = static_cast<int>(std::lround(layout.px_of_x(layout.x_min)));
    int darkest = 255;
    for (int x = x_border - 1; x <= x_border + 1; ++x)
      darkest = std::min(darkest, static_cast<int>(test::luminance(img.at(x, y_mid))));
    EXPECT_LT(darkest, 80) << figure_name(kind);
  }
  for (const auto& entry : fs::directory_iterator(dir_))
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
}

TEST_F(OneReflectorFigures, EnergyRidgeSitsAtTheReflectorsRangeColumn) {
  const Image img = figure(FigureKind::Energy);
  const FigureLayout l = raster_layout(*data_);
  const int x_lo = static_cast<int>(std::ceil(l.px_of_x(data_->d_mute_m + 0.05)));
  const int x_hi = static_cast<int>(std::floor(l.px_of_x(l.x_max))) - 2;
  int checked = 0;
  for (int i = 0; i <= 20; ++i) {
    const double m = 1.0 + 0.05 * i;
    const int y = static_cast<int>(std::lround(l.py_of_y(m)));
    int best_x = x_lo;
    for (int x = x_lo; x <= x_hi; ++x)
      if (test::luminance(img.at(x, y)) > test::luminance(img.at(best_x, y))) best_x = x;
    EXPECT_NEAR(best_x, l.px_of_x(expected_range_m(m)), 6.0) << "mileage " << m;
    ++checked;
  }
  EXPECT_EQ(checked, 21);
  // The ridge bends: 0.5 m before the closest approach it is 0.13 m (about 22 px) further out,
  // so a straight ridge would fail the checks above.
  EXPECT_GT(l.px_of_x(expected_range_m(1.0)) - l.px_of_x(expected_range_m(1.5)), 15.0);
}

// Mean (green - red) of the coloured pixels within +-4 columns of the reflector's range over
// the rows of mileage [m0, m1]; positive = the green (high) end of PiYG, negative = pink.
double green_minus_red(const Image& img, const FigureLayout& l, double m0, double m1, int* n_out) {
  double sum = 0.0;
  int n = 0;
  for (int y = static_cast<int>(l.py_of_y(m1)); y <= static_cast<int>(l.py_of_y(m0)); ++y) {
    const double m = l.y_of_py(y + 0.5);
    const int xc = static_cast<int>(std::lround(l.px_of_x(expected_range_m(m))));
    for (int x = xc - 4; x <= xc + 4; ++x) {
      const Rgb c = img.at(x, y);
      if (test::colour_distance(c, kDetectionBackground) < 30.0) continue;
      sum += c[1] - c[0];
      ++n;
    }
  }
  *n_out = n;
  return n ? sum / n : 0.0;
}

TEST_F(OneReflectorFigures, DopplerIsClosingBeforeAndOpeningAfterTheClosestApproach) {
  const Image img = figure(FigureKind::Doppler);
  const FigureLayout l = raster_layout(*data_);
  int n_before = 0, n_after = 0;
  EXPECT_GT(green_minus_red(img, l, 0.9, 1.2, &n_before), 25.0);  // v_D / v_R ~ +0.45: closing
  EXPECT_LT(green_minus_red(img, l, 1.8, 2.1, &n_after), -25.0);  // ~ -0.45: opening
  EXPECT_GT(n_before, 50);
  EXPECT_GT(n_after, 50);
  // Far from any echo the figure stays dark.
  const Rgb far = img.at(static_cast<int>(l.px_of_x(3.5)), static_cast<int>(l.py_of_y(1.5)));
  EXPECT_LT(test::colour_distance(far, kDetectionBackground), 10.0);
}

TEST_F(OneReflectorFigures, DoaSignFlipsAtTheClosestApproach) {
  // Ahead of the radar the target lies towards the sensor's -y (negative DOA, pink), behind it
  // towards +y (positive, green).
  const Image img = figure(FigureKind::Doa);
  const FigureLayout l = raster_layout(*data_);
  int n_before = 0, n_after = 0;
  EXPECT_LT(green_minus_red(img, l, 0.9, 1.2, &n_before), -20.0);
  EXPECT_GT(green_minus_red(img, l, 1.8, 2.1, &n_after), 20.0);
  EXPECT_GT(n_before, 50);
  EXPECT_GT(n_after, 50);
}

TEST_F(OneReflectorFigures, MapOccupiedPixelsOverlapTheTruthOutline) {
  const Image img = figure(FigureKind::Map);
  const FigureLayout l = map_layout(*data_);
  const double px_per_m = l.plot_width_px() / (l.x_max - l.x_min);
  ASSERT_NEAR(px_per_m, l.plot_height_px() / (l.y_max - l.y_min), 1e-6);  // equal aspect
  int occupied = 0, near_truth = 0, on_outline = 0, outline = 0, path = 0;
  for (int y = static_cast<int>(l.py_of_y(l.y_max)) + 2; y < static_cast<int>(l.py_of_y(l.y_min)) - 2; ++y) {
    for (int x = static_cast<int>(l.px_of_x(l.x_min)) + 2; x < static_cast<int>(l.px_of_x(l.x_max)) - 2; ++x) {
      const Rgb c = img.at(x, y);
      const Vec2 p(l.x_of_px(x + 0.5), l.y_of_py(y + 0.5));
      const double from_outline_px = std::abs((p - kCentre).norm() - kRadius_m) * px_per_m;
      if (test::colour_distance(c, kMapTruth) < 60.0 && from_outline_px < 3.0) ++outline;
      if (test::colour_distance(c, kMapPath) < 60.0 && std::abs(p.y() - kRadarY_m) * px_per_m < 3.0) ++path;
      if (test::distance_to_colour_map(c, kViridis) > 8.0) continue;
      ++occupied;
      if (from_outline_px < 0.10 * px_per_m) ++near_truth;
      if (from_outline_px < 3.0) ++on_outline;
    }
  }
  RecordProperty("occupied_px", occupied);
  RecordProperty("near_truth_px", near_truth);
  RecordProperty("on_outline_px", on_outline);
  RecordProperty("outline_px", outline);
  RecordProperty("path_px", path);
  EXPECT_GT(occupied, 40);
  EXPECT_GT(near_truth, occupied * 6 / 10) << near_truth << " of " << occupied;
  EXPECT_GT(on_outline, 10);
  EXPECT_GT(outline, static_cast<int>(M_PI * kRadius_m * px_per_m));  // the circle is drawn (half its length at least)
  EXPECT_GT(path, static_cast<int>(2.5 * px_per_m));                  // and the red path
}

TEST_F(OneReflectorFigures, SavedDataRedrawsTheSameFigures) {
  const FigureData back = load_figure_data(figure_data_path(prefix_));
  EXPECT_EQ(back.grid.n_rows, data_->grid.n_rows);
  EXPECT_EQ(back.slice.cells, data_->slice.cells);
  const std::string redraw = (dir_ / "redraw").string();
  draw_all_figures(back, redraw, find_gnuplot());
  for (FigureKind kind : kAllFigures) {
    const Image a = figure(kind), b = test::read_png(figure_path(redraw, kind));
    ASSERT_EQ(a.rgb.size(), b.rgb.size());
    // Titles are identical too: the run name travels in the data file.
    EXPECT_TRUE(a.rgb == b.rgb) << figure_name(kind);
  }
}

TEST_F(OneReflectorFigures, OverlayDrawsTheRadarCellsOverTheLidarMap) {
  // A lidar map holding a wall at y = 1.5 (occupied row), free below it, unknown above.
  FigureData with_lidar = *data_;
  SliceGrid lidar;
  lidar.resolution_m = 0.05;
  lidar.origin_x_m = -0.5;
  lidar.origin_y_m = -0.5;
  lidar.width = 90;
  lidar.height = 50;
  lidar.cells.assign(static_cast<std::size_t>(lidar.width * lidar.height), SliceGrid::kUnknown);
  const int wall_row = 40;  // y = 1.5 .. 1.55
  for (int iy = 0; iy < wall_row; ++iy)
    for (int ix = 0; ix < lidar.width; ++ix)
      lidar.cells[static_cast<std::size_t>(iy * lidar.width + ix)] = SliceGrid::kFree;
  for (int ix = 0; ix < lidar.width; ++ix)
    lidar.cells[static_cast<std::size_t>(wall_row * lidar.width + ix)] = SliceGrid::kOccupied;
  with_lidar.lidar = lidar;
  EXPECT_EQ(figures_of(*data_).size(), 4u);  // no lidar map, no overlay
  ASSERT_EQ(figures_of(with_lidar).size(), 5u);
  const std::string prefix = (dir_ / "overlay_run").string();
  const std::vector<fs::path> written = draw_all_figures(with_lidar, prefix, find_gnuplot());
  ASSERT_EQ(written.back(), figure_path(prefix, FigureKind::Overlay));
  const FigureLayout l = map_layout(with_lidar, true);
  const auto [w, h] = test::png_header_size(written.back());
  EXPECT_EQ(w, l.width_px);
  EXPECT_EQ(h, l.height_px);
  const Image img = test::read_png(written.back());
  // The wall row is black across the plot; the reflector's cells still show in viridis.
  const int wall_py = static_cast<int>(l.py_of_y(1.525));
  int black = 0, viridis = 0;
  for (int x = static_cast<int>(l.px_of_x(0.0)); x < static_cast<int>(l.px_of_x(3.5)); ++x)
    black += test::colour_distance(img.at(x, wall_py), kLidarOccupied) < 40.0 ? 1 : 0;
  EXPECT_GT(black, static_cast<int>(0.9 * 3.5 * l.plot_width_px() / (l.x_max - l.x_min)));
  for (int y = static_cast<int>(l.py_of_y(kCentre.y() + 0.15)); y < static_cast<int>(l.py_of_y(kCentre.y() - 0.15));
       ++y)
    for (int x = static_cast<int>(l.px_of_x(kCentre.x() - 0.15)); x < static_cast<int>(l.px_of_x(kCentre.x() + 0.15));
         ++x)
      viridis += test::distance_to_colour_map(img.at(x, y), kViridis) <= 8.0 ? 1 : 0;
  EXPECT_GT(viridis, 10);
  // The lidar map travels in the data file.
  save_figure_data(with_lidar, figure_data_path(prefix));
  const FigureData back = load_figure_data(figure_data_path(prefix));
  ASSERT_TRUE(back.lidar);
  EXPECT_EQ(back.lidar->cells, lidar.cells);
  EXPECT_EQ(back.lidar->width, lidar.width);
  EXPECT_DOUBLE_EQ(back.lidar->origin_y_m, lidar.origin_y_m);
}

}  // namespace
}  // namespace omni
