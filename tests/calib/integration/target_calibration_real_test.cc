// OpenCV's sample stereo chessboards (../shared/data/calib/opencv-stereo-chessboard, SOURCE.txt): 13 pairs of
// 640x480 images of a 9x6, 25 mm board; OpenCV's own calibration is the reference.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "calib/chessboard_detection.h"
#include "calib/target_calibration.h"
#include "core/triangulation.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

constexpr int kNumPairs = 13;

std::vector<std::string> Images(const std::string& folder, const std::string& side) {
  std::vector<std::string> paths;
  for (int i = 1; i <= 14; ++i) {
    if (i == 10) continue;  // left10 / right10 do not exist upstream.
    char name[32];
    std::snprintf(name, sizeof name, "%s%02d.jpg", side.c_str(), i);
    paths.push_back(folder + "/" + name);
  }
  return paths;
}

CameraRig NominalRig(const TargetImageDetections& d) {
  CameraRig rig;
  for (std::size_t k = 0; k < d.observations.cameras.size(); ++k) {
    Camera c;
    c.name = d.observations.cameras[k];
    c.width_px = d.image_size_px[k].x();
    c.height_px = d.image_size_px[k].y();
    c.fx_px() = c.fy_px() = 0.5 * c.width_px / std::tan(M_PI / 6);
    c.cx_px() = 0.5 * (c.width_px - 1);
    c.cy_px() = 0.5 * (c.height_px - 1);
    rig.cameras.push_back(c);
  }
  return rig;
}

TEST(TargetCalibrationReal, LeftCameraMatchesOpenCvsCalibration) {
  MOCAP_TEST_DATA_PATH(folder, "calib/opencv-stereo-chessboard");
  const ChessboardPattern pattern{9, 6, 0.025};
  const TargetImageDetections d = DetectChessboards({{"left", Images(folder, "left")}}, pattern, {});
  ASSERT_EQ(d.found[0], kNumPairs);
  TargetCalibrationOptions options;
  options.fix_aspect_ratio = true;
  const TargetCalibration calibration =
      CalibrateWithTarget(d.observations, pattern.Target(), NominalRig(d), options);
  ASSERT_TRUE(calibration.summary.IsUsable()) << calibration.summary.message;
  const Camera& c = calibration.rig.cameras[0];
  // SOURCE.txt: OpenCV 4.6 with CALIB_FIX_ASPECT_RATIO gives f = 536.109, c = (342.374, 235.596), RMS
  // 0.409 px; the stored upstream file 535.9, (342.3, 235.6), 0.393 px. Within 1 px of the first.
  constexpr double kMaxFocalErrorPx = 1, kMaxPrincipalPointErrorPx = 1;
  constexpr double kMinRmsPx = 0.35, kMaxRmsPx = 0.45;
  EXPECT_NEAR(c.fx_px(), 536.1, kMaxFocalErrorPx);
  EXPECT_EQ(c.fx_px(), c.fy_px());
  EXPECT_NEAR(c.cx_px(), 342.4, kMaxPrincipalPointErrorPx);
  EXPECT_NEAR(c.cy_px(), 235.6, kMaxPrincipalPointErrorPx);
  EXPECT_GT(calibration.summary.rms_reprojection_px, kMinRmsPx);
  EXPECT_LT(calibration.summary.rms_reprojection_px, kMaxRmsPx);
  EXPECT_EQ(calibration.summary.cameras[0].num_views, kNumPairs);
  EXPECT_EQ(calibration.summary.cameras[0].num_points, kNumPairs * 54);
  std::printf("left: f %.3f c (%.3f, %.3f) RMS %.4f px, %.2f s\n", c.fx_px(), c.cx_px(), c.cy_px(),
              calibration.summary.rms_reprojection_px, calibration.summary.elapsed_s);
}

TEST(TargetCalibrationReal, StereoPairGivesTheBaselineAndTheSquareSize) {
  MOCAP_TEST_DATA_PATH(folder, "calib/opencv-stereo-chessboard");
  const ChessboardPattern pattern{9, 6, 0.025};
  const TargetImageDetections d =
      DetectChessboards({{"left", Images(folder, "left")}, {"right", Images(folder, "right")}}, pattern, {});
  ASSERT_EQ(d.found[0], kNumPairs);
  ASSERT_EQ(d.found[1], kNumPairs);
  const TargetCalibration calibration =
      CalibrateWithTarget(d.observations, pattern.Target(), NominalRig(d), TargetCalibrationOptions{});
  ASSERT_TRUE(calibration.summary.IsUsable()) << calibration.summary.message;
  const CameraRig& rig = calibration.rig;
  // SOURCE.txt: stereoCalibrate gives |T| = 83.62 mm; adjacent corners triangulated 25.034 mm on average.
  constexpr double kBaselineM = 0.0836, kMaxBaselineErrorM = 0.5e-3;
  constexpr double kMaxMeanSquareErrorM = 0.1e-3;
  const double baseline = (rig.cameras[1].CentreInWorld() - rig.cameras[0].CentreInWorld()).norm();
  EXPECT_NEAR(baseline, kBaselineM, kMaxBaselineErrorM);
  // Triangulate every corner seen by both cameras; measure the board's edges.
  std::map<std::pair<int, int>, std::array<std::optional<Eigen::Vector2d>, 2>> seen;
  for (const TargetObservation& o : d.observations.observations)
    seen[{o.frame, o.point_id}][o.camera] = rig.cameras[o.camera].UndistortPixel(o.pixel_px);
  std::map<std::pair<int, int>, Eigen::Vector3d> points;
  for (const auto& [key, xy] : seen) {
    if (!xy[0] || !xy[1]) continue;
    const TriangulationView views[] = {{rig.cameras[0].cam_from_world, *xy[0]},
                                       {rig.cameras[1].cam_from_world, *xy[1]}};
    if (const auto x = TriangulateDlt(views)) points[key] = *x;
  }
  double sum = 0;
  int edges = 0;
  for (const auto& [key, x] : points) {
    const auto [frame, id] = key;
    for (const int next : {id % pattern.columns + 1 < pattern.columns ? id + 1 : -1, id + pattern.columns}) {
      const auto other = points.find({frame, next});
      if (next < 0 || other == points.end()) continue;
      sum += (other->second - x).norm();
      ++edges;
    }
  }
  ASSERT_GT(edges, 1000);
  const double mean = sum / edges;
  EXPECT_NEAR(mean, pattern.square_m, kMaxMeanSquareErrorM);
  std::printf(
      "stereo: baseline %.3f mm, %d edges, mean %.4f mm, RMS %.4f px (left %.4f, right %.4f), %.2f s\n",
      baseline * 1000, edges, mean * 1000, calibration.summary.rms_reprojection_px,
      calibration.summary.cameras[0].rms_reprojection_px, calibration.summary.cameras[1].rms_reprojection_px,
      calibration.summary.elapsed_s);
}

}  // namespace
}  // namespace mocap
