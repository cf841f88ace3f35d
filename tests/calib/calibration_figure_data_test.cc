// The data the calibration figures draw (apps/calibration_figures.h): each camera's final residual norms and
// the solved wand markers.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "calib/wand_calibration.h"
#include "calib/world_frame.h"
#include "tests/calib/calibration_session.h"

namespace mocap {
namespace {

using testing::NominalRig;
using testing::WandSession;

TEST(CalibrationFigureData, ResidualNormsAreTheInliersTheRmsCounts) {
  const sim::SimulatedSession session = WandSession({.num_cameras = 4, .wand_frames = 120, .noise_px = 0.2});
  const WandCalibration calibration =
      CalibrateWithWand(session.wand->observed.take, NominalRig(session.rig), WandCalibrationOptions{});
  ASSERT_TRUE(calibration.summary.IsUsable()) << calibration.summary.message;
  ASSERT_EQ(calibration.residuals_px.size(), calibration.summary.cameras.size());
  // The norms are stored as float: their RMS agrees with the summary's to float precision.
  constexpr double kMaxRmsErrorRel = 1e-6;
  for (std::size_t k = 0; k < calibration.residuals_px.size(); ++k) {
    const std::vector<float>& norms = calibration.residuals_px[k];
    const CameraCalibrationFigures& f = calibration.summary.cameras[k];
    ASSERT_EQ(static_cast<int>(norms.size()), f.num_points) << f.name;
    double sum_sq = 0;
    for (const float r : norms) sum_sq += double(r) * r;
    EXPECT_NEAR(std::sqrt(sum_sq / norms.size()), f.rms_reprojection_px,
                kMaxRmsErrorRel * f.rms_reprojection_px);
  }
}

TEST(CalibrationFigureData, NoiseFreeWandPointsLieOnTheTrueMarkers) {
  const sim::SimulatedSession session = WandSession({.num_cameras = 5, .wand_frames = 120, .noise_px = 0});
  const WandCalibration calibration =
      CalibrateWithWand(session.wand->observed.take, NominalRig(session.rig), WandCalibrationOptions{});
  ASSERT_EQ(calibration.summary.termination, Termination::kConverged) << calibration.summary.message;
  const WorldFrame frame =
      WorldFrameFromLFrame(calibration.rig, session.lframe->observed.take, WorldFrameOptions{});
  ASSERT_TRUE(frame.summary.IsUsable()) << frame.summary.message;
  // Three markers per wand frame used.
  ASSERT_EQ(calibration.wand_points_m.size(), 3u * calibration.summary.num_wand_frames);
  // Noise-free, the calibration reaches the truth to rounding (wand_calibration_test: centres to 1e-8 m):
  // every solved marker, moved into the L-frame's world, sits on a true marker of some frame.
  constexpr double kMaxPointErrorM = 1e-7;
  const MarkerTrajectories& truth = session.wand->markers;
  for (const Eigen::Vector3d& point : calibration.wand_points_m) {
    const Eigen::Vector3d in_world = frame.world_from_rig * point;
    double nearest = std::numeric_limits<double>::infinity();
    for (int f = 0; f < truth.NumFrames(); ++f)
      for (int m = 0; m < truth.NumMarkers(); ++m)
        if (const auto& s = truth.At(f, m))
          nearest = std::min(nearest, (s->position_in_world - in_world).norm());
    ASSERT_LT(nearest, kMaxPointErrorM);
  }
}

}  // namespace
}  // namespace mocap
