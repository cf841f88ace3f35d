// ChArUco detection on rendered views of a board whose pose is known (tests/calib/charuco_rendering.h).
#include "calib/charuco_detection.h"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "calib/target_calibration.h"
#include "calib/wand_calibration.h"
#include "core/error.h"
#include "tests/calib/charuco_rendering.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

namespace fs = std::filesystem;

TEST(CharucoDetection, FindsTheCornersOfRenderedBoardsAtTheirProjections) {
  const CharucoPattern pattern;  // 5x7 squares of 40 mm, markers of 30 mm, DICT_4X4_50: 24 corners.
  const fs::path dir = testing::ScratchDir("charuco_detection");
  const std::vector<testing::RenderedView> views = testing::RenderViews(dir, 16);
  double sum_sq = 0, worst = 0;
  int found = 0, visible = 0, cut_views_with_corners = 0;
  for (const testing::RenderedView& view : views) {
    const auto corners = DetectCharucoCorners(view.path, pattern, CharucoDetectionOptions{});
    visible += static_cast<int>(view.truth_px.size());
    for (const auto& [id, px] : corners) {
      ASSERT_TRUE(view.truth_px.count(id)) << view.path << ": corner " << id << " is not in the image";
      const double e = (px - view.truth_px.at(id)).norm();
      sum_sq += e * e;
      worst = std::max(worst, e);
      ++found;
    }
    if (view.truth_px.size() < 24 && !corners.empty()) ++cut_views_with_corners;
  }
  // Rendered at 4 x 4 samples per pixel with 3 grey levels of noise, the corners of seeds 3-6 were found to
  // 0.059-0.073 px RMS, 0.16-0.26 px at worst (beside the image border, at 35 degrees of tilt); without the
  // final cornerSubPix they were 0.70 px off (calib/charuco_detection.h).
  const double rms = std::sqrt(sum_sq / found);
  EXPECT_LT(rms, 0.1) << found << " corners";
  EXPECT_LT(worst, 0.4);
  EXPECT_GE(found, 0.9 * visible) << found << " of " << visible << " corners in the images";
  EXPECT_EQ(cut_views_with_corners, 4) << "the boards cut by the image border still give their corners";
  std::cout << "ChArUco: " << found << " of " << visible << " corners, RMS " << rms << " px, worst " << worst
            << " px\n";
}

TEST(CharucoDetection, CalibratesACameraFromRenderedViews) {
  const CharucoPattern pattern;
  const fs::path dir = testing::ScratchDir("charuco_calibration");
  const std::vector<testing::RenderedView> views = testing::RenderViews(dir, 16);
  CameraImages images{"cam1", {}};
  for (const testing::RenderedView& v : views) images.images.push_back(v.path);
  const TargetImageDetections d = DetectCharucoBoards({images}, pattern, CharucoDetectionOptions{});
  EXPECT_EQ(d.found[0], 16);
  EXPECT_EQ(d.image_size_px[0], Eigen::Vector2i(testing::kWidthPx, testing::kHeightPx));
  CameraRig nominal;
  nominal.cameras.push_back(NominalCamera("cam1", testing::kWidthPx, testing::kHeightPx, 60));
  TargetCalibrationOptions options;
  options.fix_k3 = true;
  const TargetCalibration calibration =
      CalibrateWithTarget(d.observations, pattern.Target(), nominal, options);
  ASSERT_EQ(calibration.summary.termination, Termination::kConverged) << calibration.summary.message;
  const Camera& got = calibration.rig.cameras[0];
  const Camera truth = testing::TrueCamera();
  std::cout << "ChArUco calibration: fx " << got.fx_px() << " fy " << got.fy_px() << " cx " << got.cx_px()
            << " cy " << got.cy_px() << " k1 " << got.intrinsics[4] << " RMS "
            << calibration.summary.rms_reprojection_px << " px\n";
  // Over this scene's seeds 3-6 (13-16 views used, the rows of cut boards left out): focal lengths within
  // 0.03-0.10%, principal points within 0.01-1.95 px (the weak parameters: they trade with the views'
  // rotations), RMS 0.050-0.067 px (the corners' own error, 0.06-0.07 px). The bounds are about twice those.
  EXPECT_NEAR(got.fx_px() / truth.fx_px(), 1, 2e-3);
  EXPECT_NEAR(got.fy_px() / truth.fy_px(), 1, 2e-3);
  EXPECT_NEAR(got.cx_px(), truth.cx_px(), 4);
  EXPECT_NEAR(got.cy_px(), truth.cy_px(), 4);
  EXPECT_LT(calibration.summary.rms_reprojection_px, 0.15);
  EXPECT_LT(calibration.summary.cameras[0].num_views, 16) << "the cut boards' rows on one line are not used";
}

TEST(CharucoDetection, ABlankImageGivesNoCornersAndBadPatternsAreNamed) {
  const fs::path dir = testing::ScratchDir("charuco_blank");
  const std::string blank = (dir / "blank.png").string();
  cv::imwrite(blank, cv::Mat(240, 320, CV_8U, cv::Scalar(128)));
  EXPECT_TRUE(DetectCharucoCorners(blank, CharucoPattern{}, CharucoDetectionOptions{}).empty());
  EXPECT_THROW(DetectCharucoCorners((dir / "none.png").string(), CharucoPattern{}, CharucoDetectionOptions{}),
               Error);
  CharucoPattern bad;
  bad.dictionary = "DICT_9X9_50";
  EXPECT_THAT([&] { bad.Check(); }, ::testing::ThrowsMessage<std::invalid_argument>(
                                        ::testing::HasSubstr("unknown ArUco dictionary 'DICT_9X9_50'")));
  CharucoPattern big{20, 20, 0.04, 0.03, "DICT_4X4_50"};
  EXPECT_THAT([&] { big.Check(); },
              ::testing::ThrowsMessage<std::invalid_argument>(::testing::HasSubstr("the board needs 200")));
  CharucoPattern lower{5, 7, 0.04, 0.03, "dict_5x5_100"};
  EXPECT_NO_THROW(lower.Check());
  EXPECT_EQ(lower.Target().points_in_target.size(), 24u);
}

}  // namespace
}  // namespace mocap
