// Pose2Sim's real demo (../shared/data/calib/pose2sim-demo-qualisys4cam): its Qualisys calibration and the
// OpenPose BODY_25B keypoints of 4 cameras x 100 frames, triangulated with the rule of its Config.toml
// (likelihood >= 0.3, likelihood-weighted DLT, cameras excluded until the mean reprojection error is <= 15
// px, at least 2 cameras, no undistortion), against Pose2Sim's own TRC.
#include <cstdio>

#include <gtest/gtest.h>

#include "calib/qualisys_import.h"
#include "core/io/openpose_json.h"
#include "core/io/trc.h"
#include "reconstruct/labelled_triangulation.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

TEST(LabelledTriangulation, ReproducesPose2SimOnItsQualisysDemo) {
  MOCAP_TEST_DATA_PATH(dir, "calib/pose2sim-demo-qualisys4cam");
  const CameraRig rig = ReadQualisysCalibration(dir + "/Calib.qca.txt");  // QTM's Z-up world kept.
  std::vector<OpenPoseCamera> cameras;
  for (int i = 1; i <= 4; ++i) {
    // The rig names cameras by serial (cam_01 ...), the folders are cam01_json ...
    cameras.push_back({rig.cameras[i - 1].name, dir + "/pose-associated/cam0" + std::to_string(i) + "_json"});
  }
  const Take take = ReadOpenPoseTake(cameras, {.names = "body25b", .frame_rate_hz = 60});
  ASSERT_EQ(take.num_frames, 100);
  LabelledTriangulationOptions options;
  options.min_weight = 0.3;
  options.max_reprojection_px = 15;
  options.undistort = false;
  const LabelledTrajectories result = TriangulateLabelledTake(take, rig, options);
  ASSERT_TRUE(result.summary.IsUsable()) << result.summary.message;
  std::printf("%s\n", result.summary.BriefReport().c_str());

  const TrcFile trc = ReadTrc(dir + "/pose-3d/S00_P00_T01_BalancingTrial_0-100.trc");
  ASSERT_EQ(trc.markers.NumFrames(), 100);
  ASSERT_EQ(trc.markers.NumMarkers(), 21);
  // Pose2Sim writes the TRC's numbers with 16-17 significant digits and computes in double precision as we
  // do; the confidences reach us as floats (7 digits), which moves a weighted point by ~1e-7 of the spread of
  // its single-view solutions (centimetres): ~1e-9 m. 1e-6 m is the acceptance's bound.
  constexpr double kMatchM = 1e-6;
  int matched = 0, compared = 0;
  double max_matched_m = 0;
  for (int m = 0; m < trc.markers.NumMarkers(); ++m) {
    const std::string& name = trc.markers.MarkerNames()[m];
    const auto label = result.markers.IndexOf(name);
    ASSERT_TRUE(label) << name;
    for (int f = 0; f < 100; ++f) {
      const auto& expected = trc.markers.At(f, m);
      if (!expected) continue;
      ++compared;
      const auto& got = result.markers.At(f, *label);
      if (!got) {
        std::printf("  %s frame %d: a gap here, Pose2Sim has (%.6f, %.6f, %.6f)\n", name.c_str(), f,
                    expected->position_in_world.x(), expected->position_in_world.y(),
                    expected->position_in_world.z());
        continue;
      }
      const Eigen::Vector3d& q = got->position_in_world;
      const Eigen::Vector3d in_trc_axes(q.y(), q.z(), q.x());  // (x, y, z)_trc = (y, z, x)_qualisys.
      const double d = (in_trc_axes - expected->position_in_world).norm();
      if (d <= kMatchM) {
        ++matched;
        max_matched_m = std::max(max_matched_m, d);
      } else {
        std::printf("  %s frame %d: %.3g m from Pose2Sim's\n", name.c_str(), f, d);
      }
    }
  }
  std::printf("%d of %d TRC points within %.0e m (largest matched difference %.3g m)\n", matched, compared,
              kMatchM, max_matched_m);
  EXPECT_EQ(compared, 2100);
  EXPECT_GE(matched, 2090);
}

}  // namespace
}  // namespace mocap
