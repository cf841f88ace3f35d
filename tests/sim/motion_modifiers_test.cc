#include "sim/motion_modifiers.h"

#include <gtest/gtest.h>

#include "core/forward_kinematics.h"
#include "core/io/model_json.h"
#include "sim/procedural_motions.h"
#include "tests/testing/test_data.h"

namespace mocap::sim {
namespace {

TEST(MotionModifiers, TimeWarpIsMonotoneAndSamplesTakeA) {
  const KinematicModel model = testing::FullBody();
  WalkOptions walk;
  walk.num_steps = 2;
  const Motion a = Walk(model, walk, 120);
  TimeWarpOptions options;
  options.duration_ratio = 1.3;
  options.wiggle = 0.4;
  const WarpedMotion w = TimeWarp(a, options);
  EXPECT_EQ(w.motion.NumFrames(), static_cast<int>(std::lround((a.NumFrames() - 1) * 1.3)) + 1);
  EXPECT_EQ(w.a_frame.front(), 0);
  EXPECT_EQ(w.a_frame.back(), a.NumFrames() - 1);
  for (std::size_t b = 1; b < w.a_frame.size(); ++b) EXPECT_GT(w.a_frame[b], w.a_frame[b - 1]);
  // Frame b of B is A at a(b): check on a frame that falls exactly between two of A's by construction.
  constexpr double kTolM = 1e-12;
  for (int b : {0, 17, 100, w.motion.NumFrames() - 1}) {
    const double x = w.a_frame[b];
    const int f0 = static_cast<int>(std::floor(x));
    const int f1 = std::min(f0 + 1, a.NumFrames() - 1);
    const Eigen::Vector3d expected =
        a.RootPositionInWorld(f0) + (x - f0) * (a.RootPositionInWorld(f1) - a.RootPositionInWorld(f0));
    EXPECT_LT((w.motion.RootPositionInWorld(b) - expected).norm(), kTolM);
  }
  options.wiggle = 1.0;
  EXPECT_THROW(TimeWarp(a, options), std::invalid_argument);
}

TEST(MotionModifiers, RotateTranslateMovesEveryMarkerRigidly) {
  const KinematicModel model = testing::FullBody();
  const Motion a = StaticPose(model, {0.1}, 120);
  const Motion b = RotateTranslate(a, 30, {0.4, 0, -0.3});
  const Eigen::Quaterniond r(Eigen::AngleAxisd(30 * M_PI / 180, Eigen::Vector3d::UnitY()));
  const auto ma = MarkerPositionsInWorld(model, SegmentPosesInWorld(model, a, 3));
  const auto mb = MarkerPositionsInWorld(model, SegmentPosesInWorld(model, b, 3));
  for (std::size_t i = 0; i < ma.size(); ++i) {
    EXPECT_LT((mb[i] - (r * ma[i] + Eigen::Vector3d(0.4, 0, -0.3))).norm(), 1e-12);
  }
}

TEST(MotionModifiers, ScaleScalesEveryLength) {
  const KinematicModel model = testing::FullBody();
  const Motion a = StaticPose(model, {0.1}, 120);
  const KinematicModel big = ScaleModel(model, 1.1);
  const auto ma = MarkerPositionsInWorld(model, SegmentPosesInWorld(model, a, 0));
  const auto mb = MarkerPositionsInWorld(big, SegmentPosesInWorld(big, ScaleMotion(a, 1.1), 0));
  for (std::size_t i = 0; i < ma.size(); ++i) EXPECT_LT((mb[i] - 1.1 * ma[i]).norm(), 1e-12);
}

TEST(MotionModifiers, HoldFrameIsStatic) {
  const KinematicModel model = testing::FullBody();
  WalkOptions walk;
  walk.num_steps = 1;
  const Motion m = HoldFrame(Walk(model, walk, 120), 10, 0.5);
  EXPECT_EQ(m.NumFrames(), 61);
  EXPECT_EQ(m.RootPositionInWorld(0), m.RootPositionInWorld(60));
}

TEST(MotionModifiers, RangeOfMotionExercisesEachListedJointWithinItsLimits) {
  const KinematicModel model = testing::FullBody();
  RangeOfMotionOptions options;
  options.joints = {"l_knee", "r_hip"};
  options.seconds_per_axis = 0.5;
  const Motion m = RangeOfMotion(model, StaticPose(model, {0.01}, 120), options);
  EXPECT_EQ(m.NumFrames(), 4 * 60 + 1);  // Knee: 1 axis, hip: 3.
  const int knee = *model.JointIndex("l_knee");
  double max_knee = 0, min_knee = 1e9;
  for (int f = 0; f < m.NumFrames(); ++f) {
    const Eigen::AngleAxisd aa(m.LocalRotation(f, knee));
    const double angle = aa.angle() * aa.axis().dot(model.joint(knee).axes[0]);
    max_knee = std::max(max_knee, angle), min_knee = std::min(min_knee, angle);
  }
  EXPECT_NEAR(max_knee, 0.7 * 150 * M_PI / 180, 0.01);
  EXPECT_GE(min_knee, -1e-9);  // The knee's lower limit is 0: no hyperextension.
}

TEST(MotionModifiers, RangeOfMotionRejectsAnUnknownJoint) {
  const KinematicModel model = testing::FullBody();
  RangeOfMotionOptions options;
  options.joints = {"l_kneee"};
  try {
    RangeOfMotion(model, StaticPose(model, {0.01}, 120), options);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("unknown joint 'l_kneee'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mocap::sim
