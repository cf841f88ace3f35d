#include "apps/plot.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/error.h"
#include "tests/testing/test_data.h"

namespace mocap::apps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string Bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return bytes.str();
}

// One panel whose window [0, 1] x [0, 1] is covered by a single red bar, with axes, labels and a title.
PlotFigure RedPanel(int width_px, int height_px) {
  PlotFigure figure;
  figure.width_px = width_px;
  figure.height_px = height_px;
  PlotPanel panel;
  panel.title = "one red bar #1";  // '#' is PLplot's escape character: it must come out as text.
  panel.x_label = "x (m)";
  panel.y_label = "count";
  panel.bars.push_back({{0, 1}, {1}, kPlotRed, kPlotBlack});
  figure.panels.push_back(panel);
  return figure;
}

int CountPixels(const cv::Mat& image, const cv::Vec3b& bgr) {
  int n = 0;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) n += image.at<cv::Vec3b>(y, x) == bgr;
  return n;
}

TEST(Plot, WritesAPngOfTheRequestedSizeWithTheLayersInTheWindow) {
  const fs::path path = testing::ScratchDir("plot_size") / "red.png";
  WritePlotPng(path, RedPanel(640, 480));
  const cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 640);
  EXPECT_EQ(image.rows, 480);
  // The bar fills the viewport, which PLplot's standard margins (plvsta) keep above half of each side of the
  // page: more than a quarter of the pixels are the bar's colour, and some (axes, ticks, text) are black.
  const int red = CountPixels(image, cv::Vec3b(kPlotRed.b, kPlotRed.g, kPlotRed.r));
  EXPECT_GT(red, 640 * 480 / 4);
  EXPECT_LT(red, 640 * 480);
  // The box around the viewport alone is some 1700 px long; text is antialiased, so count dark pixels.
  int dark = 0;
  for (int y = 0; y < image.rows; ++y)
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b& p = image.at<cv::Vec3b>(y, x);
      dark += p[0] < 100 && p[1] < 100 && p[2] < 100;
    }
  EXPECT_GT(dark, 1500);
  // The corners lie outside the viewport: background.
  EXPECT_EQ(image.at<cv::Vec3b>(0, 0), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(image.at<cv::Vec3b>(479, 639), cv::Vec3b(255, 255, 255));
}

TEST(Plot, EachFigureStartsFromTheSameState) {
  const fs::path dir = testing::ScratchDir("plot_state");
  WritePlotPng(dir / "a.png", RedPanel(320, 240));
  PlotFigure other = RedPanel(400, 300);
  other.columns = 2;
  other.panels.push_back(other.panels.front());
  other.panels.back().equal_scale = true;
  other.panels.back().y_min = 1, other.panels.back().y_max = -2;  // Reversed.
  WritePlotPng(dir / "b.png", other);
  WritePlotPng(dir / "c.png", RedPanel(320, 240));
  EXPECT_EQ(Bytes(dir / "a.png"), Bytes(dir / "c.png"));
  EXPECT_NE(Bytes(dir / "a.png"), Bytes(dir / "b.png"));
}

TEST(Plot, FiguresDrawnFromTwoThreadsAreTheSameAsOneAfterTheOther) {
  const fs::path dir = testing::ScratchDir("plot_threads");
  WritePlotPng(dir / "alone.png", RedPanel(320, 240));
  std::thread other([&] { WritePlotPng(dir / "t1.png", RedPanel(320, 240)); });
  WritePlotPng(dir / "t2.png", RedPanel(320, 240));
  other.join();
  EXPECT_EQ(Bytes(dir / "alone.png"), Bytes(dir / "t1.png"));
  EXPECT_EQ(Bytes(dir / "alone.png"), Bytes(dir / "t2.png"));
}

TEST(Plot, APathThatIsAFolderIsAnErrorNamingItAndLeavesNoFile) {
  const fs::path dir = testing::ScratchDir("plot_folder");
  const fs::path path = dir / "figure.png";
  fs::create_directory(path);
  try {
    WritePlotPng(path, RedPanel(320, 240));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path.string()));
  }
  EXPECT_TRUE(fs::is_directory(path));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);  // No temporary left.
}

TEST(Plot, AFolderThatCannotBeMadeIsAnErrorNamingTheFile) {
  const fs::path dir = testing::ScratchDir("plot_unwritable");
  std::ofstream(dir / "not_a_folder") << "x";
  const fs::path path = dir / "not_a_folder" / "figure.png";
  try {
    WritePlotPng(path, RedPanel(320, 240));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(path.string()));
  }
  EXPECT_EQ(Bytes(dir / "not_a_folder"), "x");
}

TEST(Plot, CheckRejectsBadFigures) {
  PlotFigure figure = RedPanel(32, 480);
  EXPECT_THROW(figure.Check(), std::invalid_argument);
  figure = RedPanel(640, 480);
  figure.panels.push_back(figure.panels.front());  // Two panels in one cell.
  EXPECT_THROW(figure.Check(), std::invalid_argument);
  figure = RedPanel(640, 480);
  figure.panels.front().x_max = figure.panels.front().x_min;
  EXPECT_THROW(figure.Check(), std::invalid_argument);
  figure = RedPanel(640, 480);
  figure.panels.front().points.push_back({{1, 2}, {1}, kPlotBlue});
  EXPECT_THROW(figure.Check(), std::invalid_argument);
  const fs::path path = testing::ScratchDir("plot_check") / "bad.png";
  EXPECT_THROW(WritePlotPng(path, figure), std::invalid_argument);
  EXPECT_FALSE(fs::exists(path));
}

// A 2 x 2 image from blue (0) to green (1) over the whole window, with a colour bar: the four cells show their
// colours in the viewport (kImageViewport of apps/plot.cc), and the bar right of it shows the map's colours.
TEST(Plot, DrawsAnImageLayerAndItsColourBar) {
  PlotFigure figure;
  figure.width_px = 640;
  figure.height_px = 480;
  PlotPanel panel;
  panel.title = "image";
  panel.x_label = "x (frame)";
  panel.y_label = "y (frame)";
  PlotImage image;
  image.rows = image.cols = 2;
  image.values = {0, 0, 1, 1};  // Row 0 (bottom) blue, row 1 (top) green.
  image.colour_map = {{0, 0, 255}, {0, 255, 0}};
  image.colour_bar_label = "value (m)";
  panel.images.push_back(image);
  figure.panels.push_back(panel);
  const fs::path path = testing::ScratchDir("plot_image") / "image.png";
  WritePlotPng(path, figure);
  const cv::Mat png = cv::imread(path.string(), cv::IMREAD_COLOR);
  ASSERT_EQ(png.cols, 640);
  ASSERT_EQ(png.rows, 480);
  const int bottom_y = static_cast<int>((1 - (0.11 + 0.8 * 0.25)) * 480);
  const int top_y = static_cast<int>((1 - (0.11 + 0.8 * 0.75)) * 480);
  const int left_x = static_cast<int>((0.11 + 0.69 * 0.25) * 640);
  EXPECT_EQ(png.at<cv::Vec3b>(bottom_y, left_x), cv::Vec3b(255, 0, 0));  // BGR blue.
  EXPECT_EQ(png.at<cv::Vec3b>(top_y, left_x), cv::Vec3b(0, 255, 0));     // Green.
  // Right of the viewport (x > 0.80 of the page): the bar's ramp, neither white nor black.
  int ramp = 0;
  for (int y = 0; y < png.rows; ++y)
    for (int x = static_cast<int>(0.80 * 640); x < png.cols; ++x) {
      const cv::Vec3b& p = png.at<cv::Vec3b>(y, x);
      ramp += p[2] < 50 && p[0] + p[1] > 200;
    }
  constexpr int kMinBarPixels = 500;  // The bar is some 0.03 x 0.8 of the page: about 25 x 380 px.
  EXPECT_GT(ramp, kMinBarPixels);
}

TEST(Plot, DrawsPolylinesWithALegend) {
  PlotFigure figure = RedPanel(640, 480);
  PlotPanel& panel = figure.panels.front();
  panel.bars.clear();
  panel.legend = true;
  panel.lines.push_back({{0, 1}, {0, 1}, kPlotBlue, 2, "rising"});
  panel.lines.push_back({{0, 1}, {1, 0}, {30, 160, 30}, 2, "falling"});
  const fs::path path = testing::ScratchDir("plot_lines") / "lines.png";
  WritePlotPng(path, figure);
  const cv::Mat png = cv::imread(path.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(png.empty());
  // Each diagonal crosses a viewport of some 500 px: hundreds of pixels of each colour.
  EXPECT_GT(CountPixels(png, cv::Vec3b(kPlotBlue.b, kPlotBlue.g, kPlotBlue.r)), 200);
  EXPECT_GT(CountPixels(png, cv::Vec3b(30, 160, 30)), 200);
  for (int k = 0; k <= kMaxLegendEntries; ++k) panel.lines.push_back({{0, 1}, {0, 1}, kPlotBlue, 1, "x"});
  EXPECT_THROW(figure.Check(), std::invalid_argument);
}

TEST(Plot, CheckRejectsBadImages) {
  PlotFigure figure = RedPanel(640, 480);
  PlotImage image;
  image.rows = image.cols = 2;
  image.values = {0, 1, 2};
  image.colour_map = HeatColourMap();
  figure.panels.front().images.push_back(image);
  EXPECT_THROW(figure.Check(), std::invalid_argument);
  figure.panels.front().images.front().values = {0, 1, 2, std::numeric_limits<double>::infinity()};
  EXPECT_THROW(figure.Check(), std::invalid_argument);
  figure.panels.front().images.front().values = {0, 1, 2, std::nan("")};  // A cell with no value.
  EXPECT_NO_THROW(figure.Check());
  figure.panels.front().images.front().values = {0, 1, 2, 3};
  EXPECT_NO_THROW(figure.Check());
  figure.panels.front().images.front().value_max = 0;
  EXPECT_THROW(figure.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace mocap::apps
