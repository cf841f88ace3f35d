#include "calib/world_frame.h"

#include <cmath>

#include <gtest/gtest.h>

#include "calib/wand_calibration.h"
#include "sim/scenario.h"
#include "sim/session.h"

namespace mocap {
namespace {

using nlohmann::json;

sim::SimulatedSession LFrameSession(double noise_px, double ghost_rate, int wand_frames) {
  const json scenario = {{"seed", 3},
                         {"rig", {{"num_cameras", 8}, {"k1", {-0.08, 0.02}}}},
                         {"observation", {{"noise_px", noise_px}, {"ghost_rate", ghost_rate}}},
                         {"wand", {{"enabled", wand_frames > 0}, {"num_frames", std::max(wand_frames, 1)}}},
                         {"lframe", {{"num_frames", 30}}},
                         {"takes", json::array()}};
  sim::SimulationOptions quiet;
  quiet.show_progress = false;
  return sim::SimulateSession(sim::ScenarioFromJson(scenario, "test", ""), quiet);
}

TEST(WorldFrame, TrueRigInAnotherFrameComesBackToTheWorld) {
  const sim::SimulatedSession session = LFrameSession(0.2, 0.02, 0);
  // The true rig moved into camera 1's frame: the L-frame must bring it back.
  const Rigid3d first_from_world = session.rig.cameras[0].cam_from_world;
  const CameraRig moved = TransformRig(session.rig, first_from_world);
  const WorldFrame frame = WorldFrameFromLFrame(moved, session.lframe->observed.take, WorldFrameOptions{});
  ASSERT_TRUE(frame.summary.IsUsable()) << frame.summary.message;
  // The world frame found against the truth: world_from_rig should be first_from_world's inverse.
  const Rigid3d error = frame.world_from_rig * first_from_world;  // world_from_world: identity when exact.
  // Each L-frame marker is triangulated in every frame from ~8 cameras: 0.2 px at ~5 m with fx ~1400 is 0.7
  // mm across each ray, and the frames' points scatter by ~0.5 mm per axis (measured). The mean of 30
  // frames is then good to 0.09 mm per axis, so the origin to ~0.16 mm (norm) and the floor's tilt about the
  // 0.3 m short arm to sqrt(2) 0.09 / 300 = 4.3e-4 rad. Bounds: 4 standard deviations.
  constexpr double kMaxOriginErrorM = 4 * 0.16e-3;
  constexpr double kMaxRotationErrorDeg = 4 * 4.3e-4 * 180 / M_PI;
  constexpr double kMaxFitRmsM = 4 * 0.09e-3 * 1.7;  // Four 3-D points, ~sqrt(3) axes each.
  EXPECT_LT(error.translation.norm(), kMaxOriginErrorM);
  EXPECT_LT(Eigen::AngleAxisd(error.rotation).angle() * 180 / M_PI, kMaxRotationErrorDeg);
  EXPECT_LT(frame.summary.fit_rms_m, kMaxFitRmsM);
  EXPECT_EQ(frame.summary.num_clusters, 4);
  EXPECT_EQ(frame.summary.termination, Termination::kConverged);
}

TEST(WorldFrame, NoLFrameInViewFailsWithAMessage) {
  const sim::SimulatedSession session = LFrameSession(0.2, 0.02, 0);
  Take empty = session.lframe->observed.take;
  empty.observations = {};
  const WorldFrame frame = WorldFrameFromLFrame(session.rig, empty, WorldFrameOptions{});
  EXPECT_FALSE(frame.summary.IsUsable());
  EXPECT_NE(frame.summary.message.find("found 0 static points"), std::string::npos) << frame.summary.message;
}

TEST(WorldFrame, TransformRigMovesEveryCameraTheSameWay) {
  const sim::SimulatedSession session = LFrameSession(0, 0, 0);
  const Rigid3d new_from_old(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())),
      Eigen::Vector3d(0.1, -2, 3));
  const CameraRig moved = TransformRig(session.rig, new_from_old);
  constexpr double kMaxErrorM = 1e-12;
  const Eigen::Vector3d point_in_old(0.3, 1.1, -0.4);
  for (int k = 0; k < moved.NumCameras(); ++k) {
    const Eigen::Vector3d a = session.rig.cameras[k].cam_from_world * point_in_old;
    const Eigen::Vector3d b = moved.cameras[k].cam_from_world * (new_from_old * point_in_old);
    EXPECT_LT((a - b).norm(), kMaxErrorM);
  }
}

}  // namespace
}  // namespace mocap
