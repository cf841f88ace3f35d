#include "calib/target_world_frame.h"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "calib/chessboard_detection.h"
#include "calib/target_calibration.h"
#include "calib/world_frame.h"
#include "tests/calib/calibration_session.h"

namespace mocap {
namespace {

using testing::AngleDeg;

// A camera at `centre` looking at `aim`, image y towards the floor.
Camera LookingAt(const std::string& name, const Eigen::Vector3d& centre, const Eigen::Vector3d& aim) {
  Camera c;
  c.name = name;
  c.width_px = 1280;
  c.height_px = 800;
  c.fx_px() = 900;
  c.fy_px() = 901;
  c.cx_px() = 645;
  c.cy_px() = 396;
  c.SetDistortion({-0.1, 0.02, 0.0005, -0.0003, 0});
  c.cam_from_world = testing::CamFromWorldLookingAt(centre, aim);
  return c;
}

struct FloorScene {
  CameraRig truth;
  CalibrationTarget target;
  TargetObservations observations;
};

// Three cameras 1.5-2 m up around the origin; a 9x6, 40 mm board at frame 0 flat on the floor with its
// origin at the world's (its z axis down into the floor, OpenCV's side for a board seen from above, or up),
// then held tilted above it in 20 more frames. Noise-free projections.
FloorScene MakeFloorScene(bool board_z_up) {
  FloorScene scene;
  const Eigen::Vector3d aim(0.15, 0.3, 0.1);
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * M_PI * k / 3 + 0.3;
    scene.truth.cameras.push_back(
        LookingAt("cam" + std::to_string(k + 1),
                  Eigen::Vector3d(1.6 * std::sin(a), 1.5 + 0.25 * k, 1.6 * std::cos(a)), aim));
    scene.observations.cameras.push_back(scene.truth.cameras.back().name);
  }
  scene.target = ChessboardPattern{9, 6, 0.04}.Target();
  for (int f = 0; f < 21; ++f) {
    Eigen::Matrix3d on_floor;  // Columns: the target's x, y and z axes in the world.
    if (board_z_up)
      on_floor << 1, 0, 0, 0, 0, 1, 0, -1, 0;
    else
      on_floor << 1, 0, 0, 0, 0, -1, 0, 1, 0;
    Rigid3d world_from_target = Rigid3d::FromMatrix(on_floor, Eigen::Vector3d::Zero());
    if (f > 0) {
      const Eigen::Quaterniond tilt(Eigen::AngleAxisd(0.5 * std::sin(f), Eigen::Vector3d::UnitX()) *
                                    Eigen::AngleAxisd(0.5 * std::cos(1.7 * f), Eigen::Vector3d::UnitZ()));
      world_from_target =
          Rigid3d(tilt, Eigen::Vector3d(0.1 * std::sin(2.3 * f), 0.2 + 0.3 * std::abs(std::sin(f)),
                                        0.1 * std::cos(f))) *
          world_from_target;
    }
    for (int k = 0; k < 3; ++k)
      for (const auto& [id, p] : scene.target.points_in_target) {
        const auto pixel = scene.truth.cameras[k].Project(world_from_target * p);
        if (pixel && scene.truth.cameras[k].InImage(*pixel))
          scene.observations.observations.push_back({f, k, id, *pixel});
      }
  }
  return scene;
}

TEST(TargetWorldFrame, TheBoardOnTheFloorGivesTheTruthWithoutAlignment) {
  for (const bool z_up : {false, true}) {
    const FloorScene scene = MakeFloorScene(z_up);
    const TargetCalibration calibration = CalibrateWithTarget(
        scene.observations, scene.target, testing::NominalRig(scene.truth), TargetCalibrationOptions{});
    ASSERT_EQ(calibration.summary.termination, Termination::kConverged) << calibration.summary.message;
    const TargetWorldFrame frame =
        WorldFrameFromTargetOnFloor(calibration.rig, calibration.world_from_target.at(0));
    EXPECT_TRUE(frame.warnings.empty()) << frame.warnings.front();
    const CameraRig rig = TransformRig(calibration.rig, frame.world_from_rig);
    // Noise-free: only the adjustment's rounding is left (sub-nanometre residuals over a 0.3 m board seen
    // from 2 m; the bounds leave room for its conditioning).
    constexpr double kMaxCentreErrorM = 1e-8, kMaxRotationErrorDeg = 1e-7;
    for (int k = 0; k < 3; ++k) {
      const Camera& got = rig.cameras[k];
      const Camera& want = scene.truth.cameras[k];
      EXPECT_LT((got.CentreInWorld() - want.CentreInWorld()).norm(), kMaxCentreErrorM) << got.name << z_up;
      EXPECT_LT(AngleDeg(got.cam_from_world.rotation, want.cam_from_world.rotation), kMaxRotationErrorDeg)
          << got.name << z_up;
    }
  }
}

TEST(TargetWorldFrame, ACameraBelowTheFloorIsNamed) {
  const FloorScene scene = MakeFloorScene(false);
  CameraRig rig = scene.truth;
  Camera below = LookingAt("under", Eigen::Vector3d(0.2, -0.5, 0.1), Eigen::Vector3d(0, 0.5, 0));
  rig.cameras.push_back(below);
  Eigen::Matrix3d on_floor;
  on_floor << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  const TargetWorldFrame frame =
      WorldFrameFromTargetOnFloor(rig, Rigid3d::FromMatrix(on_floor, Eigen::Vector3d::Zero()));
  ASSERT_EQ(frame.warnings.size(), 1u);
  EXPECT_THAT(frame.warnings[0], ::testing::HasSubstr("camera 'under' is 0.5"));
  // The three cameras above still set up: the world is the truth's.
  EXPECT_LT((frame.world_from_rig * Eigen::Vector3d(0.3, 0.7, -0.2) - Eigen::Vector3d(0.3, 0.7, -0.2)).norm(),
            1e-12);
}

}  // namespace
}  // namespace mocap
