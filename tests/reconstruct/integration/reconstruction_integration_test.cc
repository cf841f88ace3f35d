// Reconstruction of the default scenario's fast walk with the true rig, scored against the simulator's truth
// (the acceptance for the stages before labelling: error against what the cameras predict, ghosts,
// swaps, true marker-frames recovered).
#include <cstdio>

#include <gtest/gtest.h>

#include "calib/wand_calibration.h"
#include "calib/world_frame.h"
#include "reconstruct/reconstruction.h"
#include "sim/scenario.h"
#include "tests/reconstruct/reconstruction_truth.h"

namespace mocap {
namespace {

TEST(Reconstruction, FastWalkWithTheTrueRigMatchesTheTruth) {
  constexpr double kNoisePx = 0.15;
  sim::Scenario scenario = sim::BuiltinScenario("walk-two-speeds");  // 2% ghosts, reflections, occlusion.
  scenario.observation.noise_px = kNoisePx;
  scenario.wand_enabled = scenario.lframe_enabled = false;
  std::erase_if(scenario.takes, [](const sim::TakeSpec& t) { return t.name != "walk_fast"; });
  sim::SimulationOptions quiet;
  quiet.show_progress = false;
  const sim::SimulatedSession session = sim::SimulateSession(scenario, quiet);
  ASSERT_EQ(session.takes.size(), 1u);
  const sim::SimulatedCapture& capture = session.takes[0].capture;
  const Reconstruction r = ReconstructTake(capture.observed.take, session.rig, ReconstructionOptions{});
  ASSERT_TRUE(r.summary.IsUsable()) << r.summary.message;
  const testing::ReconstructionScore s = testing::ScoreReconstruction(r, capture, session.rig, kNoisePx);
  std::printf(
      "%s  %lld samples, %lld ghosts, %lld swaps, RMS %.4f mm (predicted %.4f), max %.3f mm, "
      "recovered %.5f of %lld marker-frames\n",
      r.summary.BriefReport().c_str(), s.samples, s.ghost_samples, s.swaps, s.rms_error_m * 1e3,
      s.predicted_rms_error_m * 1e3, s.max_error_m * 1e3, s.RecoveredFraction(), s.truth_marker_frames);
  // The acceptance's 0.5 mm, and the error is what the noise through these cameras allows: ~10^4 samples give
  // the RMS to well under 1%; 10% above the bound allows for the views the threshold drops and the nonlinear
  // estimator, and the RMS cannot be below it.
  EXPECT_LT(s.rms_error_m, 0.5e-3);
  EXPECT_LT(s.rms_error_m, 1.1 * s.predicted_rms_error_m);
  EXPECT_GT(s.rms_error_m, 0.95 * s.predicted_rms_error_m);
  EXPECT_LT(s.GhostFraction(), 1e-3);
  EXPECT_EQ(s.swaps, 0);
  // Marker-frames that two or more cameras saw in blobs of their own: before gap filling and labelling.
  EXPECT_GT(s.RecoveredFraction(), 0.995);
}

}  // namespace
}  // namespace mocap

namespace mocap {
namespace {

// The same walk with the rig that the wand calibration (nominal intrinsics, L-frame world) gives from the
// same session's calibration captures: the acceptance's calibrated-rig bound.
TEST(Reconstruction, FastWalkWithTheCalibratedRigMatchesTheTruth) {
  constexpr double kNoisePx = 0.15;
  sim::Scenario scenario = sim::BuiltinScenario("walk-two-speeds");
  scenario.observation.noise_px = kNoisePx;
  std::erase_if(scenario.takes, [](const sim::TakeSpec& t) { return t.name != "walk_fast"; });
  sim::SimulationOptions quiet;
  quiet.show_progress = false;
  const sim::SimulatedSession session = sim::SimulateSession(scenario, quiet);
  CameraRig nominal;
  for (const Camera& c : session.rig.cameras)
    nominal.cameras.push_back(NominalCamera(c.name, c.width_px, c.height_px, 60));
  const WandCalibration calibration =
      CalibrateWithWand(session.wand->observed.take, nominal, WandCalibrationOptions{});
  ASSERT_TRUE(calibration.summary.IsUsable()) << calibration.summary.message;
  const WorldFrame frame =
      WorldFrameFromLFrame(calibration.rig, session.lframe->observed.take, WorldFrameOptions{});
  ASSERT_TRUE(frame.summary.IsUsable()) << frame.summary.message;
  const CameraRig rig = TransformRig(calibration.rig, frame.world_from_rig);
  const sim::SimulatedCapture& capture = session.takes[0].capture;
  const Reconstruction r = ReconstructTake(capture.observed.take, rig, ReconstructionOptions{});
  ASSERT_TRUE(r.summary.IsUsable()) << r.summary.message;
  const testing::ReconstructionScore s = testing::ScoreReconstruction(r, capture, session.rig, kNoisePx);
  std::printf(
      "calibrated rig: %lld samples, %lld ghosts, %lld swaps, RMS %.4f mm (true-rig bound %.4f), max %.3f "
      "mm, recovered %.5f\n",
      s.samples, s.ghost_samples, s.swaps, s.rms_error_m * 1e3, s.predicted_rms_error_m * 1e3,
      s.max_error_m * 1e3, s.RecoveredFraction());
  EXPECT_LT(s.rms_error_m, 1e-3);  // The acceptance's bound with a calibrated rig.
  EXPECT_LT(s.GhostFraction(), 1e-3);
  EXPECT_EQ(s.swaps, 0);
  EXPECT_GT(s.RecoveredFraction(), 0.995);
}

}  // namespace
}  // namespace mocap
