// Reconstruction of the default scenario's fast walk with the true rig, scored against the simulator's truth
// (the acceptance for the stages before labelling: error against what the cameras predict, ghosts,
// swaps, true marker-frames recovered).
#include <cstdio>
#include <vector>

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

  const testing::CorrespondenceScore c = testing::ScoreCorrespondence(r, capture);
  std::printf(
      "correspondence: %lld marker blobs, %.5f in their own marker's point, %.5f flagged merged; %lld "
      "ghosts, "
      "%.5f rejected; %lld reflection blobs, %.5f rejected; %lld merged blobs, %.4f flagged, %.4f in a "
      "solve\n",
      c.marker_blobs, c.OwnMarkerShare(), c.MarkerFlaggedShare(), c.ghost_blobs, c.GhostsRejectedShare(),
      c.reflection_blobs, c.ReflectionsRejectedShare(), c.merged_blobs, c.MergedFlaggedShare(),
      c.MergedInSolveShare());
  // A marker's blob misses its own marker's point when too few cameras saw the marker, when it lies beyond the
  // 1 px view threshold (6.7 sigma of the noise) or a neighbour's blob took its place: the 0.5% of
  // marker-frames bounded above, per blob 0.1% (measured 0.02%).
  EXPECT_GT(c.OwnMarkerShare(), 0.999);
  // A single marker's blob is 1.0x the expected diameter (the simulator's diameters carry no noise): only a
  // point at a wrong depth flags one (measured 1 in 93,000).
  EXPECT_LT(c.MarkerFlaggedShare(), 1e-4);
  // A ghost is used only if it falls within a pixel of a point's projection: 40 markers x pi px^2 over a
  // 2-megapixel image, 6e-5 per ghost; at most one of these ~75.
  EXPECT_GE(c.ghosts_rejected, c.ghost_blobs - 1);
  // Merged blobs: those a point claims are flagged (measured 40%), the others lie beyond the gates and are
  // rejected; none may stay in a solve (without the flag 40% do, the test below).
  EXPECT_GT(c.MergedFlaggedShare(), 0.3);
  EXPECT_LT(c.MergedInSolveShare(), 0.01);
}

// The same walk with merged-blob flagging off (a factor no blob reaches) and with ten times the scenario's
// reflections (0.01 per camera and frame, each staying 10 to 60 frames): what the flag buys, and persistent
// reflections rejected.
TEST(Reconstruction, FastWalkWithoutTheMergedFlagAndWithReflections) {
  constexpr double kNoisePx = 0.15;
  sim::Scenario scenario = sim::BuiltinScenario("walk-two-speeds");
  scenario.observation.noise_px = kNoisePx;
  scenario.observation.reflection_rate = 0.01;
  scenario.wand_enabled = scenario.lframe_enabled = false;
  std::erase_if(scenario.takes, [](const sim::TakeSpec& t) { return t.name != "walk_fast"; });
  sim::SimulationOptions quiet;
  quiet.show_progress = false;
  const sim::SimulatedSession session = sim::SimulateSession(scenario, quiet);
  const sim::SimulatedCapture& capture = session.takes[0].capture;
  std::vector<double> rms_m, in_solve;  // With the flag, without.
  for (const double factor : {1.2, 1e6}) {
    ReconstructionOptions options;
    options.merged_diameter_factor = factor;
    const Reconstruction r = ReconstructTake(capture.observed.take, session.rig, options);
    ASSERT_TRUE(r.summary.IsUsable()) << r.summary.message;
    const testing::ReconstructionScore s = testing::ScoreReconstruction(r, capture, session.rig, kNoisePx);
    const testing::CorrespondenceScore c = testing::ScoreCorrespondence(r, capture);
    std::printf(
        "factor %g: RMS %.4f mm (predicted %.4f), max %.3f mm; %lld reflection blobs, %.5f rejected; %lld "
        "merged blobs, %.4f flagged, %.4f in a solve\n",
        factor, s.rms_error_m * 1e3, s.predicted_rms_error_m * 1e3, s.max_error_m * 1e3, c.reflection_blobs,
        c.ReflectionsRejectedShare(), c.merged_blobs, c.MergedFlaggedShare(), c.MergedInSolveShare());
    // A reflection is one camera's static blob: used only within a pixel of a point's projection (6e-5 per
    // blob, as a ghost); 0.1% allows one of ~1000.
    EXPECT_GT(c.ReflectionsRejectedShare(), 0.999);
    rms_m.push_back(s.rms_error_m);
    in_solve.push_back(c.MergedInSolveShare());
  }
  EXPECT_LT(in_solve[0], 0.01);
  EXPECT_GT(in_solve[1], 0.2);  // Measured 40%: those a point claims, inside the 1 px view threshold.
  // Each merged blob in a solve pulls its point by up to half a pixel in its camera, on top of the noise: the
  // same capture is less accurate without the flag (measured 0.391 against 0.398 mm RMS, max 1.1 against 2.0).
  EXPECT_LT(rms_m[0], rms_m[1]);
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
