#include "calib/target_calibration.h"

#include <cmath>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "calib/chessboard_detection.h"
#include "core/error.h"
#include "tests/calib/calibration_session.h"

namespace mocap {
namespace {

using testing::AngleDeg;

// A camera at `centre` looking at the world origin, x right, y down (towards world -Y).
Camera LookingAtOrigin(const std::string& name, const Eigen::Vector3d& centre) {
  Camera c;
  c.name = name;
  c.width_px = 640;
  c.height_px = 480;
  c.fx_px() = 600;
  c.fy_px() = 598;
  c.cx_px() = 322;
  c.cy_px() = 236;
  c.SetDistortion({-0.2, 0.08, 0.001, -0.0005, 0});
  c.cam_from_world = testing::CamFromWorldLookingAt(centre, Eigen::Vector3d::Zero());
  return c;
}

struct BoardScene {
  CameraRig truth;
  CalibrationTarget target;
  TargetObservations observations;
  double noise_sq_px2 = 0;  // Sum of the squared pixel noise added: the truth's cost.
};

struct SceneOptions {
  int num_cameras = 4;
  int num_frames = 15;
  double noise_px = 0;
  double drop_rate = 0;  // Share of corners missing at random.
  double square_m = 0.025;
  unsigned seed = 7;
};

// A 9x6, 25 mm board moved and tilted in front of cameras on an arc 0.8 m from the origin.
BoardScene MakeScene(const SceneOptions& o) {
  BoardScene scene;
  for (int k = 0; k < o.num_cameras; ++k) {
    const double a = (k - 0.5 * (o.num_cameras - 1)) * 20 * M_PI / 180;
    scene.truth.cameras.push_back(LookingAtOrigin("cam" + std::to_string(k + 1),
                                                  0.8 * Eigen::Vector3d(std::sin(a), 0.1 * k, -std::cos(a))));
    scene.observations.cameras.push_back(scene.truth.cameras.back().name);
  }
  scene.target = ChessboardPattern{9, 6, o.square_m}.Target();
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> uniform(-1, 1);
  std::uniform_real_distribution<double> unit(0, 1);
  std::normal_distribution<double> noise(0, o.noise_px);
  for (int f = 0; f < o.num_frames; ++f) {
    const Eigen::Quaterniond rotation = Eigen::AngleAxisd(0.8 * uniform(rng), Eigen::Vector3d::UnitX()) *
                                        Eigen::AngleAxisd(0.8 * uniform(rng), Eigen::Vector3d::UnitY()) *
                                        Eigen::AngleAxisd(0.3 * uniform(rng), Eigen::Vector3d::UnitZ());
    const Eigen::Vector3d centre(0.12 * uniform(rng), 0.08 * uniform(rng), 0.1 * uniform(rng));
    const Rigid3d world_from_target(rotation,
                                    centre - rotation * Eigen::Vector3d(4 * o.square_m, 2.5 * o.square_m, 0));
    for (int k = 0; k < o.num_cameras; ++k) {
      const Camera& c = scene.truth.cameras[k];
      for (const auto& [id, p] : scene.target.points_in_target) {
        const auto pixel = c.Project(world_from_target * p);
        if (!pixel || !c.InImage(*pixel) || unit(rng) < o.drop_rate) continue;
        const Eigen::Vector2d error =
            o.noise_px > 0 ? Eigen::Vector2d(noise(rng), noise(rng)) : Eigen::Vector2d::Zero();
        const Eigen::Vector2d observed = *pixel + error;
        scene.noise_sq_px2 += error.squaredNorm();
        scene.observations.observations.push_back({f, k, id, observed});
      }
    }
  }
  return scene;
}

// The cameras with nominal intrinsics (60 degrees, centred, no distortion).
CameraRig Nominal(const CameraRig& truth) {
  CameraRig rig;
  for (const Camera& c : truth.cameras) {
    Camera n;
    n.name = c.name;
    n.width_px = c.width_px;
    n.height_px = c.height_px;
    n.fx_px() = n.fy_px() = 0.5 * c.width_px / std::tan(M_PI / 6);
    n.cx_px() = 0.5 * (c.width_px - 1);
    n.cy_px() = 0.5 * (c.height_px - 1);
    rig.cameras.push_back(n);
  }
  return rig;
}

// cam_k_from_cam_0: calibration works in the first camera's frame.
Rigid3d FromFirst(const CameraRig& rig, int k) {
  return rig.cameras[k].cam_from_world * rig.cameras[0].cam_from_world.Inverse();
}

TEST(TargetCalibration, NoiseFreeBoardGivesTheTruthToMachinePrecision) {
  const BoardScene scene = MakeScene({});
  const TargetCalibration calibration =
      CalibrateWithTarget(scene.observations, scene.target, Nominal(scene.truth), TargetCalibrationOptions{});
  ASSERT_EQ(calibration.summary.termination, Termination::kConverged) << calibration.summary.message;
  // From nominal intrinsics to the truth: only rounding is left (residuals of 1e-10 px move a 0.8 m
  // baseline by ~1e-13 m; the bounds leave room for the conditioning of a 0.2 m board).
  constexpr double kMaxTranslationErrorM = 1e-9, kMaxRotationErrorDeg = 1e-8, kMaxFocalErrorPx = 1e-7;
  constexpr double kMaxDistortionError = 1e-8, kMaxRmsPx = 1e-8;
  ASSERT_EQ(calibration.rig.NumCameras(), 4);
  for (int k = 0; k < 4; ++k) {
    const Camera& got = calibration.rig.cameras[k];
    const Camera& want = scene.truth.cameras[k];
    const Rigid3d got_pose = FromFirst(calibration.rig, k), want_pose = FromFirst(scene.truth, k);
    EXPECT_LT((got_pose.translation - want_pose.translation).norm(), kMaxTranslationErrorM) << got.name;
    EXPECT_LT(AngleDeg(got_pose.rotation, want_pose.rotation), kMaxRotationErrorDeg) << got.name;
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR(got.intrinsics[i], want.intrinsics[i], kMaxFocalErrorPx) << got.name;
    for (int i = 4; i < 9; ++i)
      EXPECT_NEAR(got.intrinsics[i], want.intrinsics[i], kMaxDistortionError) << got.name;
  }
  EXPECT_LT(calibration.summary.rms_reprojection_px, kMaxRmsPx);
  EXPECT_EQ(calibration.summary.num_frames, 15);
}

TEST(TargetCalibration, NoisyPartialBoardsGiveTheNoiseAndParametersNearTheTruth) {
  constexpr double kSigmaPx = 0.5;
  const BoardScene scene =
      MakeScene({.num_frames = 30, .noise_px = kSigmaPx, .drop_rate = 0.15, .square_m = 0.045});

  const TargetCalibration calibration =
      CalibrateWithTarget(scene.observations, scene.target, Nominal(scene.truth), TargetCalibrationOptions{});
  ASSERT_EQ(calibration.summary.termination, Termination::kConverged) << calibration.summary.message;
  const TargetCalibrationSummary& s = calibration.summary;
  // Least squares leaves sum |r|^2 ~ sigma^2 (m - p) for m = 2 n residuals and p parameters, so the RMS of
  // the norm per point is sigma sqrt(2 (1 - p / m)); its relative spread is 1 / sqrt(2 (m - p)) ~ 0.7% here,
  // so 10% is far outside chance.
  const double m = 2.0 * s.num_observations;
  const double expected_rms = kSigmaPx * std::sqrt(2 * (1 - s.num_parameters / m));
  constexpr double kMaxRmsRelativeError = 0.10;
  EXPECT_NEAR(s.rms_reprojection_px / expected_rms, 1, kMaxRmsRelativeError);
  EXPECT_NEAR(s.residual_sigma_px / kSigmaPx, 1, kMaxRmsRelativeError);
  // The adjustment must reach the least-squares optimum: for a (locally linear) model with p parameters and
  // Gaussian noise, the truth's cost (the noise itself) exceeds the optimum's by sigma^2 chi^2_p, mean p and
  // standard deviation sqrt(2 p) in units of sigma^2. A solver stopped short or in another minimum leaves
  // less of a drop (or a negative one); 5 standard deviations either side.
  const double drop =
      (scene.noise_sq_px2 - s.rms_reprojection_px * s.rms_reprojection_px * s.num_observations) /
      (kSigmaPx * kSigmaPx);
  constexpr double kMaxChiSquareSds = 5;
  EXPECT_NEAR(drop, s.num_parameters, kMaxChiSquareSds * std::sqrt(2.0 * s.num_parameters));
  // The parameters' own scatter: the principal point is the weak one (it trades with the camera's rotation
  // and the tangential terms over a board that spans ~0.4 of the image); over seeds 1-3 of this scene the
  // errors reached 2.2 px in f, 4.8 px in c, 0.75 degrees and 3.7 mm in the relative poses (the chi-square
  // check above is the sharp one). The bounds are about twice those.
  constexpr double kMaxFocalErrorPx = 5, kMaxPrincipalPointErrorPx = 10, kMaxTranslationErrorM = 8e-3;
  constexpr double kMaxRotationErrorDeg = 1.5;
  for (int k = 0; k < 4; ++k) {
    const Camera& got = calibration.rig.cameras[k];
    const Camera& want = scene.truth.cameras[k];
    EXPECT_NEAR(got.fx_px(), want.fx_px(), kMaxFocalErrorPx) << got.name;
    EXPECT_NEAR(got.fy_px(), want.fy_px(), kMaxFocalErrorPx) << got.name;
    EXPECT_NEAR(got.cx_px(), want.cx_px(), kMaxPrincipalPointErrorPx) << got.name;
    EXPECT_NEAR(got.cy_px(), want.cy_px(), kMaxPrincipalPointErrorPx) << got.name;
    const Rigid3d got_pose = FromFirst(calibration.rig, k), want_pose = FromFirst(scene.truth, k);
    EXPECT_LT((got_pose.translation - want_pose.translation).norm(), kMaxTranslationErrorM) << got.name;
    EXPECT_LT(AngleDeg(got_pose.rotation, want_pose.rotation), kMaxRotationErrorDeg) << got.name;
  }
}

TEST(TargetCalibration, OutlierRoundsDropMisidentifiedCorners) {
  constexpr double kSigmaPx = 0.3, kOutlierShiftPx = 25;
  constexpr int kNumOutliers = 20;
  BoardScene scene = MakeScene({.num_cameras = 2, .noise_px = kSigmaPx});
  for (int i = 0; i < kNumOutliers; ++i)
    scene.observations.observations[37 * i + 5].pixel_px.x() += kOutlierShiftPx;
  TargetCalibrationOptions options;
  options.huber_px = 2;
  options.outlier_threshold_sigmas = 5;
  const TargetCalibration calibration =
      CalibrateWithTarget(scene.observations, scene.target, Nominal(scene.truth), options);
  ASSERT_TRUE(calibration.summary.IsUsable()) << calibration.summary.message;
  int outliers = 0;
  for (const TargetCameraFigures& c : calibration.summary.cameras) outliers += c.num_outliers;
  // 25 px is ~80 sigma: every shifted corner is rejected, and at 5 sigma an inlier only with probability
  // exp(-25 / 2) ~ 4e-6 (a few of ~1500 points at most).
  constexpr int kMaxRejectedInliers = 3;
  EXPECT_GE(outliers, kNumOutliers);
  EXPECT_LE(outliers, kNumOutliers + kMaxRejectedInliers);
  // Without the outliers the RMS is the noise's, sigma sqrt(2) less the parameters' share (< 10%).
  constexpr double kMaxRmsRelativeError = 0.1;
  EXPECT_NEAR(calibration.summary.rms_reprojection_px / (kSigmaPx * std::sqrt(2)), 1, kMaxRmsRelativeError);
}

TEST(TargetCalibration, AViewOfOneRowOfCornersIsLeftOut) {
  BoardScene scene = MakeScene({});
  // cam1 sees only the board's first row (9 corners on one line) in frame 3.
  std::vector<TargetObservation> kept;
  for (const TargetObservation& o : scene.observations.observations)
    if (!(o.camera == 0 && o.frame == 3 && o.point_id >= 9)) kept.push_back(o);
  scene.observations.observations = kept;
  const TargetCalibration calibration =
      CalibrateWithTarget(scene.observations, scene.target, Nominal(scene.truth), TargetCalibrationOptions{});
  ASSERT_EQ(calibration.summary.termination, Termination::kConverged) << calibration.summary.message;
  EXPECT_EQ(calibration.summary.cameras[0].num_views, 14);
  EXPECT_EQ(calibration.summary.cameras[0].num_outliers, 9);
  EXPECT_NEAR(calibration.rig.cameras[0].fx_px(), scene.truth.cameras[0].fx_px(), 1e-6);
  TargetCalibrationOptions keep_lines;
  keep_lines.min_view_spread = 0;
  const TargetCalibration with_line =
      CalibrateWithTarget(scene.observations, scene.target, Nominal(scene.truth), keep_lines);
  EXPECT_EQ(with_line.summary.cameras[0].num_views, 15);
}

// A target whose geometry is not the board's (here its columns 50% too far apart, as with a wrong square
// size along one axis) cannot fit: the RMS is pixels, and each camera is named in a warning.
TEST(TargetCalibration, AnImplausibleRmsIsNamedInAWarning) {
  BoardScene scene = MakeScene({.num_cameras = 2, .noise_px = 0.2});
  CalibrationTarget stretched = scene.target;
  for (auto& [id, p] : stretched.points_in_target) p.x() *= 1.5;
  const TargetCalibration good =
      CalibrateWithTarget(scene.observations, scene.target, Nominal(scene.truth), TargetCalibrationOptions{});
  const TargetCalibration bad =
      CalibrateWithTarget(scene.observations, stretched, Nominal(scene.truth), TargetCalibrationOptions{});
  ASSERT_TRUE(good.summary.IsUsable()) << good.summary.message;
  ASSERT_TRUE(bad.summary.IsUsable()) << bad.summary.message;
  for (const TargetCameraFigures& c : bad.summary.cameras) {
    std::cout << c.name << ": RMS " << c.rms_reprojection_px << " px with the stretched target\n";
    EXPECT_GT(c.rms_reprojection_px, TargetCalibrationOptions{}.max_plausible_rms_px) << c.name;
    EXPECT_TRUE(testing::Warned(bad.summary, c.name + ": RMS reprojection ")) << bad.summary.BriefReport();
    EXPECT_FALSE(testing::Warned(good.summary, c.name + ": RMS reprojection ")) << good.summary.BriefReport();
  }
}

TEST(TargetCalibration, ACameraSharingNoFrameFailsNamingIt) {
  BoardScene scene = MakeScene({.num_cameras = 3});
  // cam3 keeps only the frames no other camera keeps.
  std::vector<TargetObservation> kept;
  for (const TargetObservation& o : scene.observations.observations)
    if ((o.camera == 2) == (o.frame >= 10)) kept.push_back(o);
  scene.observations.observations = kept;
  const TargetCalibration calibration =
      CalibrateWithTarget(scene.observations, scene.target, Nominal(scene.truth), TargetCalibrationOptions{});
  EXPECT_EQ(calibration.summary.termination, Termination::kFailed);
  EXPECT_NE(calibration.summary.message.find("cam3"), std::string::npos) << calibration.summary.message;
  EXPECT_EQ(calibration.summary.message.find("cam2"), std::string::npos) << calibration.summary.message;
  EXPECT_NE(calibration.summary.message.find("not connected"), std::string::npos)
      << calibration.summary.message;
}

TEST(TargetCalibration, ACameraWithoutUsableViewsFailsNamingIt) {
  BoardScene scene = MakeScene({.num_cameras = 2});
  std::vector<TargetObservation> kept;
  for (const TargetObservation& o : scene.observations.observations)
    if (o.camera == 0 || o.point_id < 3) kept.push_back(o);
  scene.observations.observations = kept;
  const TargetCalibration calibration =
      CalibrateWithTarget(scene.observations, scene.target, Nominal(scene.truth), TargetCalibrationOptions{});
  EXPECT_EQ(calibration.summary.termination, Termination::kFailed);
  EXPECT_NE(calibration.summary.message.find("cam2"), std::string::npos) << calibration.summary.message;
}

TEST(TargetCalibration, APointTheTargetLacksIsAnError) {
  BoardScene scene = MakeScene({.num_cameras = 2, .num_frames = 5});
  scene.observations.observations[0].point_id = 999;
  EXPECT_THROW(
      CalibrateWithTarget(scene.observations, scene.target, Nominal(scene.truth), TargetCalibrationOptions{}),
      Error);
}

TEST(TargetCalibration, OneCameraWithAFixedAspectRatioKeepsIt) {
  const BoardScene scene = MakeScene({.num_cameras = 1, .num_frames = 30, .noise_px = 0.2});
  TargetCalibrationOptions options;
  options.fix_aspect_ratio = true;
  const TargetCalibration calibration =
      CalibrateWithTarget(scene.observations, scene.target, Nominal(scene.truth), options);
  ASSERT_TRUE(calibration.summary.IsUsable()) << calibration.summary.message;
  const Camera& c = calibration.rig.cameras[0];
  EXPECT_EQ(c.fx_px(), c.fy_px());  // The nominal camera's ratio, 1.
  // The true fx and fy differ by 2 px; a shared focal length falls between them.
  constexpr double kMaxFocalErrorPx = 2;
  EXPECT_NEAR(c.fx_px(), 599, kMaxFocalErrorPx);
}

}  // namespace
}  // namespace mocap
