#include "calib/camera_resection.h"

#include <array>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace mocap {
namespace {

// A camera 5 m from the origin looking at it, and two wand frames of three collinear markers each.
struct Scene {
  Rigid3d cam_from_world;
  std::vector<Eigen::Vector3d> points_m;
  std::vector<Eigen::Vector2d> xy;
};

Scene TwoWandFrames() {
  Scene scene;
  const Eigen::Quaterniond rotation(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1, 0.1).normalized()));
  scene.cam_from_world = Rigid3d(rotation, Eigen::Vector3d(0.1, -0.2, 5));
  const std::array<double, 3> along_m = {0, 0.2, 0.5};
  const Eigen::Vector3d origins[] = {{-0.4, 0.1, 0.2}, {0.3, -0.2, -0.3}};
  const Eigen::Vector3d directions[] = {Eigen::Vector3d(1, 0.2, 0).normalized(),
                                        Eigen::Vector3d(0.1, 1, 0.4).normalized()};
  for (int f = 0; f < 2; ++f) {
    for (const double a : along_m) {
      scene.points_m.push_back(origins[f] + a * directions[f]);
      const Eigen::Vector3d p = scene.cam_from_world * scene.points_m.back();
      scene.xy.push_back(p.head<2>() / p.z());
    }
  }
  return scene;
}

TEST(CameraResection, TwoNoiseFreeWandFramesGiveThePoseToMachinePrecision) {
  const Scene scene = TwoWandFrames();
  const auto got = ResectCamera(scene.points_m, scene.xy, CameraResectionOptions{});
  ASSERT_TRUE(got);
  EXPECT_EQ(got->num_inliers, 6);
  // Six exact points: only the refinement's stopping tolerance is left (OpenCV's LM stops at a relative
  // step of FLT_EPSILON, 1.2e-7: 6e-7 m at 5 m).
  constexpr double kMaxTranslationErrorM = 1e-6, kMaxRotationErrorRad = 1e-7;
  EXPECT_LT((got->cam_from_world.translation - scene.cam_from_world.translation).norm(),
            kMaxTranslationErrorM);
  EXPECT_LT(got->cam_from_world.rotation.angularDistance(scene.cam_from_world.rotation),
            kMaxRotationErrorRad);
}

TEST(CameraResection, AGrossOutlierIsRejected) {
  Scene scene = TwoWandFrames();
  // Seven points: one more on the second wand's line, then one image point moved by 30 px at f = 1400 px.
  scene.points_m.push_back(0.5 * (scene.points_m[3] + scene.points_m[4]));
  const Eigen::Vector3d p = scene.cam_from_world * scene.points_m.back();
  scene.xy.push_back(p.head<2>() / p.z());
  scene.xy[1] += Eigen::Vector2d(30.0 / 1400, 0);
  const auto got = ResectCamera(scene.points_m, scene.xy, CameraResectionOptions{});
  ASSERT_TRUE(got);
  EXPECT_EQ(got->num_inliers, 6);
  EXPECT_FALSE(got->inliers[1]);
  constexpr double kMaxTranslationErrorM = 1e-6;
  EXPECT_LT((got->cam_from_world.translation - scene.cam_from_world.translation).norm(),
            kMaxTranslationErrorM);
}

TEST(CameraResection, OneWandFrameOrTooFewPointsGiveNoPose) {
  const Scene scene = TwoWandFrames();
  // The first frame three times over: nine points on one line.
  std::vector<Eigen::Vector3d> line(scene.points_m.begin(), scene.points_m.begin() + 3);
  std::vector<Eigen::Vector2d> line_xy(scene.xy.begin(), scene.xy.begin() + 3);
  for (int copy = 0; copy < 2; ++copy) {
    for (int i = 0; i < 3; ++i) line.push_back(line[i]), line_xy.push_back(line_xy[i]);
  }
  EXPECT_FALSE(ResectCamera(line, line_xy, CameraResectionOptions{}));
  const std::vector<Eigen::Vector3d> five(scene.points_m.begin(), scene.points_m.begin() + 5);
  const std::vector<Eigen::Vector2d> five_xy(scene.xy.begin(), scene.xy.begin() + 5);
  EXPECT_FALSE(ResectCamera(five, five_xy, CameraResectionOptions{}));
}

TEST(CameraResection, BadOptionsAreNamed) {
  CameraResectionOptions options;
  options.min_inliers = 5;
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options = {};
  options.ransac_threshold = 0;
  EXPECT_THROW(options.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
