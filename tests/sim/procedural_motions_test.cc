#include "sim/procedural_motions.h"

#include <gtest/gtest.h>

#include "core/forward_kinematics.h"
#include "core/io/model_json.h"
#include "tests/testing/model_builders.h"
#include "tests/testing/test_data.h"

namespace mocap::sim {
namespace {

// Lowest capsule point of a frame.
double LowestPointY(const KinematicModel& model, const Motion& motion, int frame) {
  const auto poses = SegmentPosesInWorld(model, motion, frame);
  double lowest = 1e9;
  for (int j = 0; j < model.NumJoints(); ++j) {
    if (const auto& c = model.joint(j).capsule) {
      lowest = std::min({lowest, (poses[j] * c->from_in_segment).y() - c->radius_m,
                         (poses[j] * c->to_in_segment).y() - c->radius_m});
    }
  }
  return lowest;
}

constexpr double kFloorTolM = 1e-9;

TEST(ProceduralMotions, WalkMovesAtTheConfiguredSpeedWithTheFeetOnTheFloor) {
  const KinematicModel model = testing::FullBody();
  WalkOptions options;
  options.speed_m_s = 1.4;
  options.cadence_steps_per_min = 120;
  options.num_steps = 5;
  const Motion walk = Walk(model, options, 120);
  // Five steps at 2 steps/s: 2.5 s.
  EXPECT_EQ(walk.NumFrames(), 301);
  const Eigen::Vector3d d = walk.RootPositionInWorld(walk.NumFrames() - 1) - walk.RootPositionInWorld(0);
  EXPECT_NEAR(d.z() / 2.5, 1.4, 1e-9);
  EXPECT_NEAR(d.x(), 0, 0.05);  // Lateral sway only.
  // Centred on the origin.
  EXPECT_NEAR(walk.RootPositionInWorld(0).z() + walk.RootPositionInWorld(300).z(), 0, 1e-9);
  double min_height = 1e9, max_height = -1e9;
  for (int f = 0; f < walk.NumFrames(); ++f) {
    EXPECT_NEAR(LowestPointY(model, walk, f), 0, kFloorTolM);
    min_height = std::min(min_height, walk.RootPositionInWorld(f).y());
    max_height = std::max(max_height, walk.RootPositionInWorld(f).y());
  }
  // The pelvis bobs by a few centimetres.
  EXPECT_GT(max_height - min_height, 0.01);
  EXPECT_LT(max_height - min_height, 0.10);
  walk.Check();
}

TEST(ProceduralMotions, FastWalkSwingsMoreThanSlowWalk) {
  const KinematicModel model = testing::FullBody();
  WalkOptions fast, slow;
  fast.speed_m_s = 1.6, fast.cadence_steps_per_min = 125, fast.knee_swing_flexion_deg = 65;
  slow.speed_m_s = 0.8, slow.cadence_steps_per_min = 90, slow.knee_swing_flexion_deg = 50;
  auto hip_range = [&](const Motion& m) {
    const int hip = *model.JointIndex("r_hip");
    double lo = 1e9, hi = -1e9;
    for (int f = 0; f < m.NumFrames(); ++f) {
      const Eigen::Quaterniond& q = m.LocalRotation(f, hip);
      const double angle = 2 * std::atan2(q.x(), q.w());
      lo = std::min(lo, angle), hi = std::max(hi, angle);
    }
    return hi - lo;
  };
  EXPECT_GT(hip_range(Walk(model, fast, 120)), hip_range(Walk(model, slow, 120)) * 1.3);
}

TEST(ProceduralMotions, MotionsInPlaceStayOnTheFloorWithoutSliding) {
  const KinematicModel model = testing::FullBody();
  const std::vector<Motion> motions = {JumpingJacks(model, {}, 120), StepsInPlace(model, {}, 120),
                                       Squats(model, {}, 120),       KneeToElbow(model, {}, 120),
                                       ArmCircles(model, {}, 120),   StaticPose(model, {}, 120)};
  for (const Motion& m : motions) {
    m.Check();
    const Eigen::Vector3d start = m.RootPositionInWorld(0);
    for (int f = 0; f < m.NumFrames(); ++f) {
      ASSERT_GE(LowestPointY(model, m, f), -kFloorTolM);
      EXPECT_LT((m.RootPositionInWorld(f) - start).head<1>().norm(), 0.35);
    }
    // Starts and ends in the neutral pose, so sequences join.
    for (int j = 1; j < model.NumJoints(); ++j) {
      EXPECT_LT(m.LocalRotation(0, j).angularDistance(m.LocalRotation(m.NumFrames() - 1, j)), 1e-6)
          << model.joint(j).name;
    }
  }
}

TEST(ProceduralMotions, HopsLeaveTheFloor) {
  const KinematicModel model = testing::FullBody();
  HopsOptions options;
  options.num_hops = 2;
  options.height_m = 0.15;
  const Motion hops = Hops(model, options, 120);
  double highest = 0;
  for (int f = 0; f < hops.NumFrames(); ++f) highest = std::max(highest, LowestPointY(model, hops, f));
  EXPECT_NEAR(highest, 0.15, 0.01);
}

TEST(ProceduralMotions, ArmCirclesTurnTheShoulderFullCircles) {
  const KinematicModel model = testing::FullBody();
  ArmCirclesOptions options;
  options.forward = 2;
  options.backward = 1;
  const Motion m = ArmCircles(model, options, 120);
  // The wrist goes above the head (a full circle), forward and backward.
  const int wrist = *model.JointIndex("l_wrist"), head = *model.JointIndex("head");
  int above = 0;
  for (int f = 0; f < m.NumFrames(); ++f) {
    const auto p = JointPositionsInWorld(model, m, f);
    above += p[wrist].y() > p[head].y();
  }
  EXPECT_GT(above, 0.1 * m.NumFrames());
  EXPECT_NEAR(m.NumFrames(), 3 * 1.2 * 120 + 1, 1);
}

TEST(ProceduralMotions, SequenceConcatenatesTheGymnasticsParts) {
  const KinematicModel model = testing::FullBody();
  JumpingJacksOptions jacks;
  StepsInPlaceOptions steps;
  SquatsOptions squats;
  KneeToElbowOptions knees;
  const std::vector<Motion> parts = {JumpingJacks(model, jacks, 120), StepsInPlace(model, steps, 120),
                                     Squats(model, squats, 120), KneeToElbow(model, knees, 120)};
  const Motion sequence = Sequence(parts, 0.25);
  int expected = 3 * 30;
  for (const Motion& p : parts) expected += p.NumFrames();
  EXPECT_EQ(sequence.NumFrames(), expected);
  sequence.Check();
  // Frames of the second part are copied, moved horizontally only.
  const int second = parts[0].NumFrames() + 30;
  EXPECT_NEAR(sequence.RootPositionInWorld(second).y(), parts[1].RootPositionInWorld(0).y(), 1e-12);
}

TEST(ProceduralMotions, AModelWithoutTheJointsIsRejected) {
  const KinematicModel single("one", {testing::MakeJoint("root", -1, JointType::kFree)});
  EXPECT_THROW(Walk(single, {}, 120), std::invalid_argument);
  EXPECT_THROW(StaticPose(single, {}, 120), std::invalid_argument);
}

}  // namespace
}  // namespace mocap::sim
