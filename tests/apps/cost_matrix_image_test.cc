#include "apps/cost_matrix_image.h"

#include <filesystem>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "tests/testing/test_data.h"

namespace mocap::apps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(CostMatrixImage, PoolsByTheMeanOfBlocksAndOfTheCellsAtTheEdge) {
  CostMatrix cost(5, 7);
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 7; ++j) cost(i, j) = 10 * i + j;
  const PooledCostMatrix pooled =
      PoolCostMatrix(cost, 4, CostPooling::kMean);  // 7 > 4: factor 2, 3 x 4 blocks.
  ASSERT_EQ(pooled.factor, 2);
  ASSERT_EQ(pooled.rows, 3);
  ASSERT_EQ(pooled.cols, 4);
  constexpr double kExact = 1e-12;  // Means of a few small integers.
  EXPECT_NEAR(pooled.values[0], (0 + 1 + 10 + 11) / 4.0, kExact);
  EXPECT_NEAR(pooled.values[3], (6 + 16) / 2.0, kExact);           // Last column: one column of cells.
  EXPECT_NEAR(pooled.values[2 * 4 + 3], 46, kExact);               // The corner: one cell.
  EXPECT_NEAR(pooled.values[2 * 4 + 0], (40 + 41) / 2.0, kExact);  // Last row.
  const PooledCostMatrix same = PoolCostMatrix(cost, 7, CostPooling::kMean);
  EXPECT_EQ(same.factor, 1);
  EXPECT_EQ(same.values[5 * 7 - 1], 46);
}

TEST(CostMatrixImage, FigureHasFramesOnItsAxesAndThePathAtFullPrecision) {
  CostMatrix cost = CostMatrix::Zero(3000, 2500);
  cost(10, 20) = 1;
  DtwPath path;
  for (int k = 0; k < 2500; ++k) path.push_back({k + k / 5, k});
  const PlotFigure figure = CostMatrixFigure(cost, path, {"fast", "slow", "d^q (no unit)", ""});
  ASSERT_EQ(figure.panels.size(), 1u);
  const PlotPanel& panel = figure.panels.front();
  EXPECT_EQ(panel.x_min, -0.5);
  EXPECT_EQ(panel.x_max, 2499.5);
  EXPECT_EQ(panel.y_min, -0.5);
  EXPECT_EQ(panel.y_max, 2999.5);
  EXPECT_THAT(panel.x_label, HasSubstr("B: slow (frame)"));
  EXPECT_THAT(panel.y_label, HasSubstr("A: fast (frame)"));
  EXPECT_THAT(panel.title, HasSubstr("A = fast, B = slow"));
  ASSERT_EQ(panel.images.size(), 1u);
  const PlotImage& image = panel.images.front();
  EXPECT_LE(std::max(image.rows, image.cols), kMaxCostImageCells);
  EXPECT_THAT(image.colour_bar_label, HasSubstr("d^q (no unit), mean of 5 x 5 cells"));
  ASSERT_EQ(panel.lines.size(), 1u);
  ASSERT_EQ(panel.lines[0].x.size(), path.size());
  for (std::size_t k = 0; k < path.size(); k += 97) {
    EXPECT_EQ(panel.lines[0].x[k], path[k].b);
    EXPECT_EQ(panel.lines[0].y[k], path[k].a);
  }
}

// A's frames go up, B's to the right: a path a = b / 2 (B twice as long) shows as a shallow white line, and
// its mirror a = 2 b stays black.
TEST(CostMatrixImage, ThePathIsDrawnWhereItsCellsAre) {
  constexpr int kRowsA = 60, kColsB = 120;
  const CostMatrix cost = CostMatrix::Zero(kRowsA, kColsB);
  DtwPath path;
  for (int b = 0; b < kColsB; ++b) path.push_back({b / 2, b});
  const fs::path png = testing::ScratchDir("cost_matrix_path") / "cost.png";
  WriteCostMatrixPng(png, cost, path, {"a", "b", "cost", ""});
  const cv::Mat image = cv::imread(png.string(), cv::IMREAD_COLOR);
  ASSERT_EQ(image.cols, kCostFigureWidthPx);
  ASSERT_EQ(image.rows, kCostFigureHeightPx);
  // The viewport is kImageViewport of apps/plot.cc: x in [0.11, 0.80], y in [0.11, 0.91] of the page.
  // The brightest pixel within 1 px of a cell's centre: the 2 px antialiased line is spread over up to three
  // pixels across, and the mapping below truncates to whole pixels.
  auto pixel = [&](double b, double a) {
    const int x = static_cast<int>((0.11 + 0.69 * (b + 0.5) / kColsB) * kCostFigureWidthPx);
    const int y = static_cast<int>((1 - (0.11 + 0.80 * (a + 0.5) / kRowsA)) * kCostFigureHeightPx);
    cv::Vec3b brightest(0, 0, 0);
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const cv::Vec3b& p = image.at<cv::Vec3b>(y + dy, x + dx);
        if (p[0] + p[1] + p[2] > brightest[0] + brightest[1] + brightest[2]) brightest = p;
      }
    return brightest;
  };
  constexpr int kBright = 200, kDark = 60;  // Antialiased white line; black cells.
  int on_path = 0, off_path_dark = 0, samples = 0;
  for (int b = 10; b < 110; b += 7) {
    ++samples;
    const cv::Vec3b p = pixel(b, b / 2);  // The path's own cell.
    on_path += p[0] > kBright && p[1] > kBright && p[2] > kBright;
    if (2 * b / 3 < kRowsA - 5) {
      const cv::Vec3b q = pixel(b / 3.0, 2 * b / 3.0);
      off_path_dark += q[0] < kDark && q[1] < kDark && q[2] < kDark;
    }
  }
  EXPECT_EQ(on_path, samples);
  EXPECT_GT(off_path_dark, samples / 2);
}

TEST(CostMatrixImage, TakeNamesComeFromStemsOrTheTakeFolder) {
  EXPECT_EQ(TakeName("OUT/takes/walk_slow/ik/motion.bvh"), "walk_slow");
  EXPECT_EQ(TakeName("OUT/takes/walk_fast/ik/angles.csv"), "walk_fast");
  EXPECT_EQ(TakeName("OUT/takes/walk_fast/reconstruct/markers.c3d"), "walk_fast");
  EXPECT_EQ(TakeName("/data/02_01.amc"), "02_01");
  EXPECT_EQ(TakeName("walk.bvh"), "walk");
}

TEST(CostMatrixImage, CostLabelsNameTheUnit) {
  CostOptions options;
  EXPECT_THAT(CostLabel(options), HasSubstr("no unit"));
  options.measure = CostMeasure::kPoints;
  EXPECT_THAT(CostLabel(options), HasSubstr("m^2"));
  options.points.square_root = true;
  EXPECT_THAT(CostLabel(options), HasSubstr("(m)"));
}

}  // namespace
}  // namespace mocap::apps
