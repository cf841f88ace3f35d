#include "calib/wand_calibration.h"

#include <cmath>

#include <gtest/gtest.h>

#include "calib/world_frame.h"
#include "tests/calib/calibration_session.h"

namespace mocap {
namespace {

using testing::AngleDeg;
using testing::NominalRig;
using testing::WandSession;

TEST(WandCalibration, NoiseFreeWaveGivesTheTrueRigToMachinePrecision) {
  const sim::SimulatedSession session = WandSession({.num_cameras = 5, .wand_frames = 120, .noise_px = 0});
  const WandCalibration calibration =
      CalibrateWithWand(session.wand->observed.take, NominalRig(session.rig), WandCalibrationOptions{});
  ASSERT_EQ(calibration.summary.termination, Termination::kConverged) << calibration.summary.message;
  const WorldFrame frame =
      WorldFrameFromLFrame(calibration.rig, session.lframe->observed.take, WorldFrameOptions{});
  ASSERT_TRUE(frame.summary.IsUsable()) << frame.summary.message;
  const CameraRig rig = TransformRig(calibration.rig, frame.world_from_rig);
  // From 28% off in focal length and no distortion to the truth: only what the solver's stopping tolerances
  // leave (1e-10 relative): centres to 1e-8 m, orientations to the angle that is at 5 m (2e-9 rad).
  constexpr double kMaxCentreErrorM = 1e-8, kMaxRotationErrorDeg = 1e-7, kMaxFocalErrorRel = 1e-9;
  constexpr double kMaxDistortionError = 1e-8;
  for (int k = 0; k < rig.NumCameras(); ++k) {
    const Camera& got = rig.cameras[k];
    const Camera& want = session.rig.cameras[k];
    EXPECT_LT((got.CentreInWorld() - want.CentreInWorld()).norm(), kMaxCentreErrorM) << got.name;
    EXPECT_LT(AngleDeg(got.cam_from_world.rotation, want.cam_from_world.rotation), kMaxRotationErrorDeg);
    EXPECT_LT(std::abs(got.fx_px() / want.fx_px() - 1), kMaxFocalErrorRel);
    EXPECT_LT(std::abs(got.fy_px() / want.fy_px() - 1), kMaxFocalErrorRel);
    EXPECT_LT(std::abs(got.distortion().k1 - want.distortion().k1), kMaxDistortionError);
    EXPECT_LT(std::abs(got.distortion().k2 - want.distortion().k2), kMaxDistortionError);
  }
  EXPECT_LT(calibration.summary.rms_reprojection_px, 1e-8);
}

TEST(WandCalibration, NoisyWaveLeavesResidualsAtTheNoiseAndTheWandAtItsLength) {
  constexpr double kNoisePx = 0.2;
  const sim::SimulatedSession session =
      WandSession({.num_cameras = 6, .wand_frames = 300, .noise_px = kNoisePx, .ghost_rate = 0.02});
  const WandCalibration calibration =
      CalibrateWithWand(session.wand->observed.take, NominalRig(session.rig), WandCalibrationOptions{});
  const WandCalibrationSummary& s = calibration.summary;
  ASSERT_EQ(s.termination, Termination::kConverged) << s.message;
  ASSERT_EQ(calibration.rig.NumCameras(), 6);
  // With n scalar residuals and p free parameters, a least-squares fit at the truth's noise leaves a per-axis
  // RMS of sigma sqrt(1 - p / n); its sampling error is 1 / sqrt(2 n), below 1% here. 10% is the bound.
  const double n = 2.0 * s.num_observations, p = s.num_parameters;
  const double expected_rms_per_axis_px = kNoisePx * std::sqrt(1 - p / n);
  EXPECT_NEAR(s.rms_reprojection_px / std::sqrt(2.0), expected_rms_per_axis_px,
              0.1 * expected_rms_per_axis_px);
  EXPECT_NEAR(s.residual_sigma_px, kNoisePx, 0.1 * kNoisePx);
  // Wand length, triangulated end to end per frame: its mean is within 4 standard errors of 0.5 m.
  const double standard_error_m = s.wand_length_sd_m / std::sqrt(s.num_wand_frames);
  EXPECT_NEAR(s.wand_length_mean_m, 0.5, 4 * standard_error_m);
  // Each end is triangulated from 2-6 views at ~5 m: 0.2 px is 0.7 mm across a ray, so a length varies by
  // about a millimetre; 1.5 mm bounds its standard deviation.
  EXPECT_LT(s.wand_length_sd_m, 1.5e-3);
  // Ghosts (0.02 per camera frame) made some frames ambiguous or left no outlier: none may reach the fit.
  for (const CameraCalibrationFigures& c : s.cameras) {
    EXPECT_GT(c.num_points, 500) << c.name;
    EXPECT_LT(c.num_outliers, c.num_points / 100) << c.name;
  }
}

TEST(WandCalibration, SharedIntrinsicsAreOneValueSolvedFromEveryCamera) {
  constexpr double kNoisePx = 0.2;
  const sim::SimulatedSession session =
      WandSession({.num_cameras = 6, .wand_frames = 300, .noise_px = kNoisePx, .identical_cameras = true});
  WandCalibrationOptions separate_options, shared_options;
  shared_options.share_focal = shared_options.share_principal_point = shared_options.share_distortion = true;
  const WandCalibration separate =
      CalibrateWithWand(session.wand->observed.take, NominalRig(session.rig), separate_options);
  const WandCalibration shared =
      CalibrateWithWand(session.wand->observed.take, NominalRig(session.rig), shared_options);
  ASSERT_EQ(separate.summary.termination, Termination::kConverged) << separate.summary.message;
  ASSERT_EQ(shared.summary.termination, Termination::kConverged) << shared.summary.message;
  // One value: every camera carries the first camera's intrinsics exactly.
  for (const Camera& c : shared.rig.cameras)
    EXPECT_EQ(c.intrinsics, shared.rig.cameras[0].intrinsics) << c.name;
  // Six cameras' views for one focal length: its standard deviation is below every per-camera one, and the
  // error is within 5 of it.
  const double truth_fx = session.rig.cameras[0].fx_px();
  const double shared_sd = shared.summary.cameras[0].focal_sd_rel;
  for (const CameraCalibrationFigures& f : separate.summary.cameras) EXPECT_LT(shared_sd, f.focal_sd_rel);
  EXPECT_LT(std::abs(shared.rig.cameras[0].fx_px() / truth_fx - 1), 5 * shared_sd);
  EXPECT_NEAR(shared.rig.cameras[0].distortion().k1, -0.05, 0.01);
}

TEST(WandCalibration, SharedIntrinsicsNeedOneImageSize) {
  const sim::SimulatedSession session = WandSession({.num_cameras = 3, .wand_frames = 60, .noise_px = 0});
  CameraRig initial = NominalRig(session.rig);
  initial.cameras[2] = NominalCamera(initial.cameras[2].name, 1280, 720, 60);
  WandCalibrationOptions options;
  options.share_focal = true;
  const WandCalibration calibration = CalibrateWithWand(session.wand->observed.take, initial, options);
  EXPECT_EQ(calibration.summary.termination, Termination::kFailed);
  EXPECT_NE(calibration.summary.message.find("cam03 differ"), std::string::npos)
      << calibration.summary.message;
}

TEST(WandCalibration, CamerasThatShareNoFramesAreNamed) {
  sim::SimulatedSession session = WandSession({.num_cameras = 4, .wand_frames = 120, .noise_px = 0});
  // cam03 and cam04 see the wand only in frames the first two never see it in.
  Take& take = session.wand->observed.take;
  ObservationsByFrame kept;
  for (int frame = 0; frame < take.observations.NumIndexedFrames(); ++frame) {
    for (const Observation2d& o : take.observations.Frame(frame)) {
      if ((o.camera < 2) == (frame < 60)) kept.Add(frame, o);
    }
  }
  take.observations = kept;
  const WandCalibration calibration =
      CalibrateWithWand(take, NominalRig(session.rig), WandCalibrationOptions{});
  EXPECT_EQ(calibration.summary.termination, Termination::kFailed);
  EXPECT_NE(calibration.summary.message.find("not connected: cam03, cam04"), std::string::npos)
      << calibration.summary.message;
}

TEST(WandCalibration, TooFewFramesIsAFailureNotACrash) {
  sim::SimulatedSession session = WandSession({.num_cameras = 3, .wand_frames = 10, .noise_px = 0});
  const WandCalibration calibration =
      CalibrateWithWand(session.wand->observed.take, NominalRig(session.rig), WandCalibrationOptions{});
  EXPECT_FALSE(calibration.summary.IsUsable());
  EXPECT_NE(calibration.summary.message.find("at least 15 are needed"), std::string::npos)
      << calibration.summary.message;
}

TEST(WandCalibration, BadOptionsAreNamed) {
  WandCalibrationOptions options;
  options.wand.marker_positions_m = {0, 0.25, 0.5};
  EXPECT_THROW(options.Check(), std::invalid_argument);
  options = {};
  options.huber_px = 0;
  EXPECT_THROW(options.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
