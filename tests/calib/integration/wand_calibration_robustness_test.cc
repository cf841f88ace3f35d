// The calibration issue's acceptance beyond the default wave (wand_calibration_integration_test.cc): the
// default scenario's 12 cameras with a 2000-frame wave, and its 600-frame wave with 10% extra gross outlier
// blobs. Nominal intrinsics, the L-frame's world, compared with the simulator's truth without alignment.
#include <algorithm>
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include "calib/wand_calibration.h"
#include "calib/world_frame.h"
#include "core/observation.h"
#include "tests/calib/calibration_session.h"

namespace mocap {
namespace {

constexpr double kNoisePx = 0.2;  // The built-in scenarios' centroid noise, per axis.

sim::SimulatedSession DefaultSession(int wand_frames, double extra_ghost_rate) {
  sim::Scenario scenario = sim::BuiltinScenario("walk-two-speeds");
  scenario.takes.clear();
  scenario.wand.num_frames = wand_frames;
  scenario.observation.ghost_rate += extra_ghost_rate;
  sim::SimulationOptions quiet;
  quiet.show_progress = false;
  return sim::SimulateSession(scenario, quiet);
}

struct Bounds {
  double focal_rel, centre_m, rotation_deg;
};

// Calibrates the session's wave, sets the L-frame's world and checks every camera against the truth and the
// RMS against sigma sqrt(1 - p / n); returns the summary for the caller's own checks.
WandCalibrationSummary CalibrateAndCompare(const sim::SimulatedSession& session, const Bounds& bounds) {
  const WandCalibration calibration = CalibrateWithWand(
      session.wand->observed.take, testing::NominalRig(session.rig), WandCalibrationOptions{});
  const WandCalibrationSummary& s = calibration.summary;
  EXPECT_EQ(s.termination, Termination::kConverged) << s.message;
  if (!s.IsUsable()) return s;
  const WorldFrame frame =
      WorldFrameFromLFrame(calibration.rig, session.lframe->observed.take, WorldFrameOptions{});
  EXPECT_TRUE(frame.summary.IsUsable()) << frame.summary.message;
  if (!frame.summary.IsUsable()) return s;
  const CameraRig rig = TransformRig(calibration.rig, frame.world_from_rig);
  EXPECT_EQ(rig.NumCameras(), session.rig.NumCameras());
  double max_centre_m = 0, max_rotation_deg = 0, max_focal_rel = 0;
  for (int k = 0; k < std::min(rig.NumCameras(), session.rig.NumCameras()); ++k) {
    const Camera& got = rig.cameras[k];
    const Camera& want = session.rig.cameras[k];
    const double centre_m = (got.CentreInWorld() - want.CentreInWorld()).norm();
    const double rotation_deg = testing::AngleDeg(got.cam_from_world.rotation, want.cam_from_world.rotation);
    const double focal_rel =
        std::max(std::abs(got.fx_px() / want.fx_px() - 1), std::abs(got.fy_px() / want.fy_px() - 1));
    EXPECT_LT(centre_m, bounds.centre_m) << got.name;
    EXPECT_LT(rotation_deg, bounds.rotation_deg) << got.name;
    EXPECT_LT(focal_rel, bounds.focal_rel) << got.name;
    max_centre_m = std::max(max_centre_m, centre_m);
    max_rotation_deg = std::max(max_rotation_deg, rotation_deg);
    max_focal_rel = std::max(max_focal_rel, focal_rel);
  }
  const double n = 2.0 * s.num_observations, p = s.num_parameters;
  const double expected_rms_per_axis_px = kNoisePx * std::sqrt(1 - p / n);
  EXPECT_NEAR(s.rms_reprojection_px / std::sqrt(2.0), expected_rms_per_axis_px,
              0.1 * expected_rms_per_axis_px);
  std::cout << "largest errors: centre " << max_centre_m * 1e3 << " mm, orientation " << max_rotation_deg
            << " deg, focal " << max_focal_rel << " (relative); RMS per axis "
            << s.rms_reprojection_px / std::sqrt(2.0) << " px against " << expected_rms_per_axis_px
            << " px; wand length " << s.wand_length_mean_m * 1e3 << " +- " << s.wand_length_sd_m * 1e3
            << " mm; " << s.elapsed_s << " s\n";
  return s;
}

TEST(WandCalibration, LongWaveMatchesTheTruthWithoutAlignment) {
  const sim::SimulatedSession session = DefaultSession(2000, 0);
  // The acceptance's bounds. Errors shrink as sqrt(2000 / 600) from the 600-frame wave's (1.1-1.5 mm
  // largest over seeds 1-4): measured on seeds 1-3 of this wave 0.82, 0.68 and 0.46 mm, orientations
  // 0.016-0.018 degrees, focal lengths within 1.4e-4.
  const Bounds bounds{.focal_rel = 1e-3, .centre_m = 1e-3, .rotation_deg = 0.05};
  CalibrateAndCompare(session, bounds);
}

TEST(WandCalibration, ExtraGrossOutliersAreRejectedAndCounted) {
  // 0.3 extra ghosts per camera frame, uniform over the image: 2298 false blobs, 11% of the wand's 20 538.
  constexpr double kExtraGhostRate = 0.3;
  const sim::SimulatedSession session = DefaultSession(600, kExtraGhostRate);
  ASSERT_GT(session.wand->observed.counts.ghosts, 2000);
  // The clean 600-frame wave's bounds (wand_calibration_integration_test.cc): the ghosts must cost no
  // accuracy. Measured: centres 1.00 mm, orientations 0.028 degrees, focal lengths 1.9e-4.
  const Bounds bounds{.focal_rel = 1e-3, .centre_m = 2e-3, .rotation_deg = 0.05};
  const WandCalibrationSummary s = CalibrateAndCompare(session, bounds);
  // Detection drops a ghost unless it lies on the wand's line at the right spacing ratio, where it makes the
  // camera frame ambiguous; one that slips into a detection is an outlier of the adjustment. Both are
  // counted; together they may cost at most 1% of the wand's camera frames and points (measured: 31
  // ambiguous camera frames of 6877, 3 outliers of 20 538 points), and the fit keeps the wand's blobs of
  // every frame it found.
  int found = 0, ambiguous = 0, outliers = 0, points = 0;
  for (const CameraCalibrationFigures& c : s.cameras)
    found += c.wand_found, ambiguous += c.wand_ambiguous, outliers += c.num_outliers, points += c.num_points;
  std::cout << "ghosts " << session.wand->observed.counts.ghosts << ", ambiguous camera frames " << ambiguous
            << " of " << found + ambiguous << ", outliers " << outliers << " of " << points + outliers
            << "\n";
  EXPECT_GT(ambiguous, 0);
  EXPECT_LT(ambiguous, 0.01 * found);
  EXPECT_LT(outliers, 0.01 * points);
  EXPECT_GT(points, 0.99 * 3 * found);
}

// The "a camera with 20 points": cam06 of a 6-camera, 300-frame wave at 0.2 px keeps the wand in
// only 7 frames spread over the wave (21 points), too few to share 15 with any camera for an essential
// matrix, so that it is placed by resection after the first adjustment round, then adjusted with the others.
constexpr int kSparseFrames = 7;

Take WithSparseCam06(Take take) {
  const auto found = std::find(take.cameras.begin(), take.cameras.end(), "cam06");
  EXPECT_NE(found, take.cameras.end());
  const int sparse = static_cast<int>(found - take.cameras.begin());
  // The frames where cam06 sees exactly the wand's three blobs (the wave has no ghosts), 7 of them evenly
  // spaced.
  std::vector<int> with_wand;
  for (int frame = 0; frame < take.observations.NumIndexedFrames(); ++frame) {
    const auto blobs = take.observations.Frame(frame);
    const auto n =
        std::count_if(blobs.begin(), blobs.end(), [&](const Observation2d& o) { return o.camera == sparse; });
    if (n == 3) with_wand.push_back(frame);
  }
  EXPECT_GE(static_cast<int>(with_wand.size()), 10 * kSparseFrames);
  std::vector<bool> keep(take.observations.NumIndexedFrames(), false);
  for (int i = 0; i < kSparseFrames; ++i)
    keep[with_wand[(2 * i + 1) * with_wand.size() / (2 * kSparseFrames)]] = true;
  ObservationsByFrame kept;
  for (int frame = 0; frame < take.observations.NumIndexedFrames(); ++frame) {
    for (const Observation2d& o : take.observations.Frame(frame))
      if (o.camera != sparse || keep[frame]) kept.Add(frame, o);
  }
  take.observations = kept;
  return take;
}

// The rig in the L-frame's world.
CameraRig InWorld(const WandCalibration& calibration, const sim::SimulatedSession& session) {
  const WorldFrame frame =
      WorldFrameFromLFrame(calibration.rig, session.lframe->observed.take, WorldFrameOptions{});
  EXPECT_TRUE(frame.summary.IsUsable()) << frame.summary.message;
  return TransformRig(calibration.rig, frame.world_from_rig);
}

double CentreErrorM(const CameraRig& rig, const sim::SimulatedSession& session, int k) {
  return (rig.cameras[k].CentreInWorld() - session.rig.cameras[k].CentreInWorld()).norm();
}

// After the best rigid alignment of all centres with the truth's: the error that the rig's shape
// uncertainty (CameraCalibrationFigures::centre_sd_m) describes.
double ShapeCentreErrorM(const CameraRig& rig, const sim::SimulatedSession& session, int k) {
  return CentreErrorM(TransformRig(rig, testing::TruthFromRigByCentres(rig, session.rig)), session, k);
}

TEST(WandCalibration, ACameraWithTwentyPointsIsPlacedByResection) {
  const sim::SimulatedSession session = testing::WandSession({.num_cameras = 6, .wand_frames = 300});
  const Take& full_take = session.wand->observed.take;
  const WandCalibration full =
      CalibrateWithWand(full_take, testing::NominalRig(session.rig), WandCalibrationOptions{});
  const WandCalibration calibration = CalibrateWithWand(
      WithSparseCam06(full_take), testing::NominalRig(session.rig), WandCalibrationOptions{});
  const WandCalibrationSummary& s = calibration.summary;
  ASSERT_EQ(full.summary.termination, Termination::kConverged) << full.summary.message;
  ASSERT_EQ(s.termination, Termination::kConverged) << s.message;
  const int sparse = 5;
  const CameraCalibrationFigures& f = s.cameras[sparse];
  ASSERT_EQ(f.name, "cam06");
  EXPECT_EQ(f.num_points, 3 * kSparseFrames);
  // The resection's RANSAC may leave a point out (its count of inliers); the adjustment then uses all 21.
  EXPECT_TRUE(testing::Warned(s, "cam06: placed by resection from ")) << s.BriefReport();
  EXPECT_TRUE(testing::Warned(s, "wand points of 21 ")) << s.BriefReport();
  EXPECT_TRUE(testing::Warned(s, "cam06: 21 wand points, nominal intrinsics solved")) << s.BriefReport();
  EXPECT_TRUE(testing::Warned(s, "cam06: only 21 wand points")) << s.BriefReport();
  const CameraRig rig = InWorld(calibration, session), full_rig = InWorld(full, session);
  // cam06, from nominal intrinsics (focal 11-28% off, no distortion) and 21 points at ~5 m: its focal length
  // is solved from 7 frames, and the depth-focal coupling moves it along its axis by its distance times the
  // focal error. The adjustment states that focal SD (measured 1.1e-3: 5.5 mm at 5 m; the full wave's cam06 is
  // 1.6 mm from the truth) and the centre's in the rig's shape (measured 2.6 mm, the error 1.7 mm); the errors are
  // within 5 of them (a standard normal exceeds 5 in 6e-7 of draws; the centre's is the norm of a 3-D error
  // whose largest axis has that SD, after the best rigid alignment of the centres). The focal SD itself
  // stays below 0.5%: 25 mm at 5 m, the accuracy a 20-point camera can have.
  constexpr double kMaxSparseFocalSdRel = 5e-3;
  const double centre_m = ShapeCentreErrorM(rig, session, sparse);
  const double focal_rel = std::abs(rig.cameras[sparse].fx_px() / session.rig.cameras[sparse].fx_px() - 1);
  std::cout << "cam06 by resection: centre error " << CentreErrorM(rig, session, sparse) * 1e3
            << " mm in the world, " << centre_m * 1e3 << " mm in the rig's shape (SD " << f.centre_sd_m * 1e3
            << " mm), orientation SD " << f.rotation_sd_deg << " deg, focal error " << focal_rel << " (SD "
            << f.focal_sd_rel << "); from the full wave: centre error "
            << CentreErrorM(full_rig, session, sparse) * 1e3 << " mm\n";
  EXPECT_LT(f.focal_sd_rel, kMaxSparseFocalSdRel);
  EXPECT_LT(focal_rel, 5 * f.focal_sd_rel);
  EXPECT_LT(centre_m, 5 * std::sqrt(3.0) * f.centre_sd_m);
  // The other cameras keep the full wave's accuracy: the full wave's errors in the world are 0.6-2.5 mm,
  // with cam06 sparse 0.9-3.1 mm, and 5 mm bounds them. Their focal lengths move from the full wave's by
  // less than 3 of their SDs (measured up to 0.75; the centres move by 0.6-1.8 mm, about as much as their
  // errors).
  constexpr double kMaxOtherCentreErrorM = 5e-3;
  for (int k = 0; k < sparse; ++k) {
    const double shift_m = (rig.cameras[k].CentreInWorld() - full_rig.cameras[k].CentreInWorld()).norm();
    const double focal_shift_rel = std::abs(rig.cameras[k].fx_px() / full_rig.cameras[k].fx_px() - 1);
    std::cout << rig.cameras[k].name << ": centre error " << CentreErrorM(rig, session, k) * 1e3
              << " mm (full wave " << CentreErrorM(full_rig, session, k) * 1e3 << "), shift " << shift_m * 1e3
              << " mm, focal shift " << focal_shift_rel / s.cameras[k].focal_sd_rel << " SD\n";
    EXPECT_LT(CentreErrorM(rig, session, k), kMaxOtherCentreErrorM) << rig.cameras[k].name;
    EXPECT_LT(focal_shift_rel, 3 * s.cameras[k].focal_sd_rel) << rig.cameras[k].name;
  }
}

TEST(WandCalibration, AResectedCameraWithFewPointsHoldsGivenIntrinsics) {
  const sim::SimulatedSession session = testing::WandSession({.num_cameras = 6, .wand_frames = 300});
  WandCalibrationOptions options;
  options.intrinsics_given = true;
  const WandCalibration calibration =
      CalibrateWithWand(WithSparseCam06(session.wand->observed.take), session.rig, options);
  const WandCalibrationSummary& s = calibration.summary;
  ASSERT_EQ(s.termination, Termination::kConverged) << s.message;
  const int sparse = 5;
  EXPECT_TRUE(testing::Warned(s, "cam06: 21 wand points, intrinsics held at their start")) << s.BriefReport();
  EXPECT_EQ(calibration.rig.cameras[sparse].intrinsics, session.rig.cameras[sparse].intrinsics);
  // With its intrinsics known, 21 points fix its pose: 0.2 px at 1400 px is 0.7 mm across each ray at 5 m,
  // and the wand points' spread of about a metre across the view turns that into a millimetre or so along
  // the axis: the stated SD in the rig's shape (measured 0.7 mm, the error 1.5 mm in the world) bounds the
  // error after the best rigid alignment as above.
  const CameraRig rig = InWorld(calibration, session);
  const double centre_m = ShapeCentreErrorM(rig, session, sparse);
  std::cout << "cam06 by resection, intrinsics given: centre error "
            << CentreErrorM(rig, session, sparse) * 1e3 << " mm in the world, " << centre_m * 1e3
            << " mm in the rig's shape (SD " << s.cameras[sparse].centre_sd_m * 1e3 << " mm)\n";
  EXPECT_LT(centre_m, 5 * std::sqrt(3.0) * s.cameras[sparse].centre_sd_m);
}

}  // namespace
}  // namespace mocap
