// Reconstruction of the default scenario's fast walk with the true rig, scored against the simulator's truth
// (the acceptance for the stages before labelling: error against what the cameras predict, ghosts,
// swaps, true marker-frames recovered).
#include <cstdio>

#include <gtest/gtest.h>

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
