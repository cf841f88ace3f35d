// WandCalibrationOptions::solver: the plain sparse reference solves the same problem as the Schur solver, so
// the two reach the same minimum (mocap bench calib times one against the other).
#include <cmath>

#include <gtest/gtest.h>

#include "calib/wand_calibration.h"
#include "tests/calib/calibration_session.h"

namespace mocap {
namespace {

using testing::AngleDeg;
using testing::NominalRig;
using testing::WandSession;

TEST(WandCalibrationSolver, PlainSparseReachesTheSchurRig) {
  const sim::SimulatedSession session = WandSession({.num_cameras = 4, .wand_frames = 120, .noise_px = 0.2});
  WandCalibrationOptions options;
  const WandCalibration schur =
      CalibrateWithWand(session.wand->observed.take, NominalRig(session.rig), options);
  options.solver = BundleAdjustmentSolver::kPlainSparse;
  const WandCalibration plain =
      CalibrateWithWand(session.wand->observed.take, NominalRig(session.rig), options);
  ASSERT_EQ(schur.summary.termination, Termination::kConverged) << schur.summary.message;
  ASSERT_EQ(plain.summary.termination, Termination::kConverged) << plain.summary.message;
  ASSERT_EQ(plain.rig.NumCameras(), schur.rig.NumCameras());
  // Both stop at the same minimum of the same cost, to the solvers' tolerances (1e-10 relative in cost and
  // parameters): a thousandth of the noise's effect on the rig (~1e-3 m, 0.1 degree, 1e-3 in focal length)
  // separates "the same rig" from a different local minimum or a different problem.
  constexpr double kMaxCentreDifferenceM = 1e-6, kMaxRotationDifferenceDeg = 1e-4,
                   kMaxFocalDifferenceRel = 1e-6;
  for (int k = 0; k < schur.rig.NumCameras(); ++k) {
    const Camera &a = schur.rig.cameras[k], &b = plain.rig.cameras[k];
    EXPECT_LT((a.CentreInWorld() - b.CentreInWorld()).norm(), kMaxCentreDifferenceM) << a.name;
    EXPECT_LT(AngleDeg(a.cam_from_world.rotation, b.cam_from_world.rotation), kMaxRotationDifferenceDeg)
        << a.name;
    EXPECT_LT(std::abs(a.fx_px() / b.fx_px() - 1), kMaxFocalDifferenceRel) << a.name;
  }
  EXPECT_EQ(plain.summary.num_observations, schur.summary.num_observations);
  EXPECT_NEAR(plain.summary.rms_reprojection_px, schur.summary.rms_reprojection_px, 1e-6);
}

}  // namespace
}  // namespace mocap
