#include "apps/calibration_figures.h"

#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "tests/testing/test_data.h"

namespace mocap::apps {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr double kExactM = 1e-12;

// Four cameras on a circle of radius 3 m, 2 m above the floor, each looking at the origin.
CameraRig RingRig() {
  CameraRig rig;
  for (int k = 0; k < 4; ++k) {
    const double a = k * M_PI / 2;
    const Eigen::Vector3d centre(3 * std::cos(a), 2, 3 * std::sin(a));
    const Eigen::Vector3d forward = -centre.normalized();
    const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitY()).normalized();
    const Eigen::Vector3d down = forward.cross(right);
    Eigen::Matrix3d world_from_cam;
    world_from_cam << right, down, forward;
    Camera c;
    c.name = "cam" + std::to_string(k + 1);
    c.width_px = 640, c.height_px = 480;
    c.cam_from_world.rotation = Eigen::Quaterniond(world_from_cam.transpose());
    c.cam_from_world.translation = -(world_from_cam.transpose() * centre);
    rig.cameras.push_back(c);
  }
  return rig;
}

std::vector<Eigen::Vector3d> Sweep() {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 300; ++i)
    points.emplace_back(std::sin(0.1 * i), 1 + 0.5 * std::cos(0.07 * i), std::cos(0.13 * i));
  return points;
}

TEST(CalibrationFigures, TheLayoutShowsXzFromAboveAndXyFromTheSide) {
  const CameraRig rig = RingRig();
  const std::vector<Eigen::Vector3d> sweep = Sweep();
  const PlotFigure figure = CameraLayoutFigure(rig, sweep, "wand sweep");
  ASSERT_EQ(figure.panels.size(), 2u);
  const PlotPanel& top = figure.panels[0];
  const PlotPanel& side = figure.panels[1];
  EXPECT_EQ(top.y_label, "z (m)");
  EXPECT_EQ(side.y_label, "y (m)");
  EXPECT_THAT(top.title, HasSubstr("4 cameras, wand sweep (300 points)"));
  // From above, looking down -y with x to the right, z grows downwards (a right-handed, Y-up world).
  EXPECT_GT(top.y_min, top.y_max);
  EXPECT_LT(side.y_min, side.y_max);
  EXPECT_TRUE(top.equal_scale && side.equal_scale);
  ASSERT_EQ(top.points.size(), 2u);
  ASSERT_EQ(top.points[0].x.size(), sweep.size());
  EXPECT_NEAR(top.points[0].x[7], sweep[7].x(), kExactM);
  EXPECT_NEAR(top.points[0].y[7], sweep[7].z(), kExactM);
  EXPECT_NEAR(side.points[0].y[7], sweep[7].y(), kExactM);
  // Cameras: centres, names, and axis lines that point at the origin they look at.
  const PlotPoints& cameras = top.points[1];
  ASSERT_EQ(cameras.x.size(), 4u);
  ASSERT_EQ(top.texts.size(), 4u);
  const PlotSegments& axes = top.segments.at(0);
  for (int k = 0; k < 4; ++k) {
    EXPECT_EQ(top.texts[k].text, rig.cameras[k].name);
    EXPECT_NEAR(cameras.x[k], 3 * std::cos(k * M_PI / 2), 1e-9);
    EXPECT_NEAR(cameras.y[k], 3 * std::sin(k * M_PI / 2), 1e-9);
    EXPECT_NEAR(side.points[1].y[k], 2, 1e-9);
    const Eigen::Vector2d along(axes.x1[k] - axes.x0[k], axes.y1[k] - axes.y0[k]);
    const Eigen::Vector2d to_origin(-cameras.x[k], -cameras.y[k]);
    EXPECT_GT(along.normalized().dot(to_origin.normalized()), 0.999);
  }
  // Everything drawn lies inside the windows.
  for (const PlotPanel* p : {&top, &side}) {
    for (const PlotPoints& layer : p->points) {
      for (std::size_t i = 0; i < layer.x.size(); ++i) {
        EXPECT_GT(layer.x[i], std::min(p->x_min, p->x_max));
        EXPECT_LT(layer.x[i], std::max(p->x_min, p->x_max));
        EXPECT_GT(layer.y[i], std::min(p->y_min, p->y_max));
        EXPECT_LT(layer.y[i], std::max(p->y_min, p->y_max));
      }
    }
  }
}

TEST(CalibrationFigures, OneHistogramPerCameraOnASharedRange) {
  std::vector<CameraResiduals> cameras;
  for (int k = 0; k < 5; ++k) {
    CameraResiduals c{"cam" + std::to_string(k + 1), 0.25 + 0.01 * k, {}};
    for (int i = 0; i < 100 * (k + 1); ++i) c.residuals_px.push_back(static_cast<float>(0.001 * i * (k + 1)));
    cameras.push_back(c);
  }
  const PlotFigure figure = ReprojectionHistogramsFigure(cameras);
  EXPECT_EQ(figure.columns, 3);
  EXPECT_EQ(figure.rows, 2);
  ASSERT_EQ(figure.panels.size(), 5u);
  const double largest = 0.001 * 499 * 5;
  for (int k = 0; k < 5; ++k) {
    const PlotPanel& p = figure.panels[k];
    EXPECT_EQ(p.title, "cam" + std::to_string(k + 1) + ": RMS 0.2" + std::to_string(5 + k) + "0 px, " +
                           std::to_string(100 * (k + 1)) + " points");
    EXPECT_EQ(p.x_label, "reprojection error (px)");
    EXPECT_EQ(p.x_max, static_cast<float>(largest));
    ASSERT_EQ(p.bars.size(), 1u);
    EXPECT_EQ(p.bars[0].heights.size(), static_cast<std::size_t>(kReprojectionHistogramBins));
    const double total = std::accumulate(p.bars[0].heights.begin(), p.bars[0].heights.end(), 0.0);
    EXPECT_EQ(total, 100 * (k + 1));
    EXPECT_GE(p.y_max, *std::max_element(p.bars[0].heights.begin(), p.bars[0].heights.end()));
  }
}

TEST(CalibrationFigures, WritesBothFiguresAsPngsThatAreNotBlank) {
  const fs::path dir = testing::ScratchDir("calibration_figures");
  std::vector<CameraResiduals> cameras;
  for (const Camera& c : RingRig().cameras) {
    CameraResiduals r{c.name, 0.3, {}};
    for (int i = 0; i < 200; ++i)
      r.residuals_px.push_back(static_cast<float>(0.6 * std::fmod(i * 0.618, 1.0)));
    cameras.push_back(r);
  }
  const std::vector<std::string> names =
      WriteCalibrationFigures(dir, RingRig(), Sweep(), "wand sweep", cameras);
  EXPECT_EQ(names, (std::vector<std::string>{kCameraLayoutPng, kReprojectionHistogramsPng}));
  const PlotFigure layout = CameraLayoutFigure(RingRig(), Sweep(), "wand sweep");
  const PlotFigure histograms = ReprojectionHistogramsFigure(cameras);
  for (const auto& [name, figure] : {std::pair{names[0], &layout}, std::pair{names[1], &histograms}}) {
    const cv::Mat image = cv::imread((dir / name).string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty()) << name;
    EXPECT_EQ(image.cols, figure->width_px) << name;
    EXPECT_EQ(image.rows, figure->height_px) << name;
    // Axes, text, points or bars: a few thousand pixels at least differ from the white background.
    int drawn = 0;
    for (int y = 0; y < image.rows; ++y)
      for (int x = 0; x < image.cols; ++x) drawn += image.at<cv::Vec3b>(y, x) != cv::Vec3b(255, 255, 255);
    EXPECT_GT(drawn, 5000) << name;
  }
}

}  // namespace
}  // namespace mocap::apps
