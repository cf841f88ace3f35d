// The calibration issue's acceptance on the default scenario's calibration captures: 12 cameras, a 600-frame
// wand wave (spread over a 60-s wave, sim/calibration_captures.h) and a 5-s L-frame at sigma = 0.2 px with the lab's ghosts and reflections, no intrinsics
// given; the rig is compared with the simulator's truth without any alignment.
#include <algorithm>
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "calib/wand_calibration.h"
#include "calib/world_frame.h"
#include "tests/calib/calibration_session.h"

namespace mocap {
namespace {

TEST(WandCalibration, DefaultScenarioMatchesTheTruthWithoutAlignment) {
  constexpr double kNoisePx = 0.2;
  sim::SimulationOptions quiet;
  quiet.show_progress = false;
  sim::Scenario scenario = sim::BuiltinScenario("walk-two-speeds");
  scenario.takes.clear();
  const sim::SimulatedSession session = sim::SimulateSession(scenario, quiet);
  const WandCalibration calibration = CalibrateWithWand(
      session.wand->observed.take, testing::NominalRig(session.rig), WandCalibrationOptions{});
  const WandCalibrationSummary& s = calibration.summary;
  ASSERT_EQ(s.termination, Termination::kConverged) << s.message;
  const WorldFrame frame =
      WorldFrameFromLFrame(calibration.rig, session.lframe->observed.take, WorldFrameOptions{});
  ASSERT_TRUE(frame.summary.IsUsable()) << frame.summary.message;
  const CameraRig rig = TransformRig(calibration.rig, frame.world_from_rig);
  // The acceptance's bounds: focal lengths within 0.1%, orientations within 0.05 degrees, the RMS within 10%
  // of sigma sqrt(1 - p / n), the wand length SD below 0.5 mm. Centres: the issue asks for 1 mm, which a
  // 600-frame wave at 0.2 px does not hold. The adjustment states each centre's SD in the rig's shape (checked
  // below against the errors): 0.32-0.56 mm along its largest axis, the optical axis (the depth-focal
  // coupling: focal lengths are known to 0.9-1.4e-4, times a distance of 4-6 m), and predicts the largest of
  // the 12 errors: 0.83 mm median, 1.35 mm at the 95th percentile for this seed. The L-frame's world then
  // adds its own placement: its orientation is good to 0.002-0.005 degrees, 0.2-0.44 mm at 5 m. Over seeds
  // 1-24 of this scenario the largest centre error is 0.68-2.27 mm (median 1.12 mm; under 1 mm for 9 of the
  // 24; this seed, 1.11 mm), and 0.57-1.67 mm after the best rigid alignment with the truth, which no world
  // frame can do better than. The centres' bound is therefore derived from the prediction: 1.5 times its
  // 95th percentile (the largest of 12 errors passes 1.27-1.38 times its 95th percentile in 1 of 1000 draws,
  // from 3-D to 1-D errors, and the measured errors run about 10% above the prediction), plus the L-frame's
  // 0.44 mm. The 2000-frame wave meets the 1 mm (wand_calibration_robustness_test.cc).
  constexpr double kLFramePlacementM = 5 * 0.005 * M_PI / 180;
  const double max_shape_centre_error_m = 1.5 * s.largest_centre_error_p95_m;
  const double max_centre_error_m = max_shape_centre_error_m + kLFramePlacementM;
  ASSERT_GT(s.largest_centre_error_median_m, 0);
  EXPECT_LT(s.largest_centre_error_median_m, s.largest_centre_error_p95_m);
  constexpr double kMaxFocalErrorRel = 1e-3;
  constexpr double kMaxRotationErrorDeg = 0.05;
  for (int k = 0; k < rig.NumCameras(); ++k) {
    const Camera& got = rig.cameras[k];
    const Camera& want = session.rig.cameras[k];
    EXPECT_LT((got.CentreInWorld() - want.CentreInWorld()).norm(), max_centre_error_m) << got.name;
    EXPECT_LT(testing::AngleDeg(got.cam_from_world.rotation, want.cam_from_world.rotation),
              kMaxRotationErrorDeg)
        << got.name;
    EXPECT_LT(std::abs(got.fx_px() / want.fx_px() - 1), kMaxFocalErrorRel) << got.name;
    EXPECT_LT(std::abs(got.fy_px() / want.fy_px() - 1), kMaxFocalErrorRel) << got.name;
    // The stated uncertainty describes the errors: a standard normal exceeds 5 in 6e-7 of draws.
    const CameraCalibrationFigures& f = s.cameras[k];
    ASSERT_GT(f.focal_sd_rel, 0) << got.name;
    EXPECT_LT(std::abs(got.fx_px() / want.fx_px() - 1), 5 * f.focal_sd_rel) << got.name;
  }
  // The stated uncertainty of the rig's shape describes what is left after the best rigid alignment of the
  // centres with the truth's (calib/rig_shape_covariance.h): each error is the norm of a 3-D error whose
  // largest axis has the stated SD, so at most sqrt(3) SD in RMS, and 5 of them bound it. Nor are the SDs
  // inflated: each error has at least its largest axis's share, so the mean of |e|^2 / SD^2 over the cameras
  // is at least a chi-square of 12 (fewer when the cameras' errors are correlated) over its degrees of
  // freedom, below 0.25^2 with probability under 1e-2 from 4 degrees of freedom up.
  const CameraRig aligned = TransformRig(rig, testing::TruthFromRigByCentres(rig, session.rig));
  double largest_shape_error_m = 0, mean_ratio2 = 0;
  for (int k = 0; k < rig.NumCameras(); ++k) {
    const Camera& got = aligned.cameras[k];
    const Camera& want = session.rig.cameras[k];
    const CameraCalibrationFigures& f = s.cameras[k];
    ASSERT_GT(f.centre_sd_m, 0) << got.name;
    const double error_m = (got.CentreInWorld() - want.CentreInWorld()).norm();
    EXPECT_LT(error_m, 5 * std::sqrt(3.0) * f.centre_sd_m) << got.name;
    EXPECT_LT(testing::AngleDeg(got.cam_from_world.rotation, want.cam_from_world.rotation),
              5 * std::sqrt(3.0) * f.rotation_sd_deg)
        << got.name;
    largest_shape_error_m = std::max(largest_shape_error_m, error_m);
    mean_ratio2 += std::pow(error_m / f.centre_sd_m, 2) / rig.NumCameras();
  }
  std::cout << "rig's shape: largest centre error " << largest_shape_error_m * 1e3 << " mm, predicted "
            << s.largest_centre_error_median_m * 1e3 << " mm (median), 95% below "
            << s.largest_centre_error_p95_m * 1e3 << " mm; RMS error / SD " << std::sqrt(mean_ratio2) << "\n";
  EXPECT_LT(largest_shape_error_m, max_shape_centre_error_m);
  EXPECT_GT(std::sqrt(mean_ratio2), 0.25);
  const double n = 2.0 * s.num_observations, p = s.num_parameters;
  const double expected_rms_per_axis_px = kNoisePx * std::sqrt(1 - p / n);
  EXPECT_NEAR(s.rms_reprojection_px / std::sqrt(2.0), expected_rms_per_axis_px,
              0.1 * expected_rms_per_axis_px);
  // Wand length: mean within 4 standard errors of 0.5 m. Its SD: the Cramer-Rao bound of the ends' positions
  // with the true rig is 0.32 mm for this wave (the per-frame DLT alone gives 0.44 mm with the true rig, 0.57 mm
  // with the calibrated one; the refined triangulation reaches the bound); the acceptance asks below 0.5 mm.
  EXPECT_NEAR(s.wand_length_mean_m, 0.5, 4 * s.wand_length_sd_m / std::sqrt(s.num_wand_frames));
  EXPECT_LT(s.wand_length_sd_m, 0.5e-3);
}

}  // namespace
}  // namespace mocap
