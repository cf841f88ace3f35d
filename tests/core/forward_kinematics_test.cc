#include "core/forward_kinematics.h"

#include <numbers>

#include <gtest/gtest.h>

#include "tests/testing/model_builders.h"

namespace mocap {
namespace {

using testing::MakeJoint;

constexpr double kTolM = 1e-12;

// A planar 3-joint arm: root (free) at the origin, a shoulder (ball) at the root, an elbow (hinge about z)
// 0.3 m down the upper arm along +x, a hand end (fixed) 0.25 m further.
KinematicModel Arm() {
  std::vector<Joint> joints(4);
  joints[0] = MakeJoint("root", -1, JointType::kFree);
  joints[1] = MakeJoint("shoulder", 0, JointType::kBall, {0, 0, 0});
  joints[2] = MakeJoint("elbow", 1, JointType::kHinge, {0.3, 0, 0});
  joints[2].axes = {Eigen::Vector3d::UnitZ()};
  joints[3] = MakeJoint("hand", 2, JointType::kFixed, {0.25, 0, 0});
  std::vector<Marker> markers = {{"ELB", 2, {0, 0.02, 0}}, {"HAND", 3, {0, 0, 0}}};
  return KinematicModel("arm", joints, markers);
}

TEST(ForwardKinematics, ZeroPoseIsRestPose) {
  const KinematicModel model = Arm();
  const Motion motion(model.JointNames(), 1, 100);
  const auto positions = JointPositionsInWorld(model, motion, 0);
  EXPECT_LT((positions[0] - Eigen::Vector3d(0, 0, 0)).norm(), kTolM);
  EXPECT_LT((positions[2] - Eigen::Vector3d(0.3, 0, 0)).norm(), kTolM);
  EXPECT_LT((positions[3] - Eigen::Vector3d(0.55, 0, 0)).norm(), kTolM);
  const auto markers = MarkerPositionsInWorld(model, SegmentPosesInWorld(model, motion, 0));
  EXPECT_LT((markers[0] - Eigen::Vector3d(0.3, 0.02, 0)).norm(), kTolM);
}

TEST(ForwardKinematics, HandComputedThreeJointChain) {
  const KinematicModel model = Arm();
  Motion motion(model.JointNames(), 1, 100);
  const double pi = std::numbers::pi;
  motion.RootPositionInWorld(0) = {1, 0.5, -2};
  // Root turned +90° about y: its +x points to world -z.
  motion.LocalRotation(0, 0) = QuaternionFromAxisAngle<double>(Eigen::Vector3d::UnitY(), pi / 2);
  // Shoulder raises the arm +30° about z; elbow bends a further +90° about z.
  motion.LocalRotation(0, 1) = QuaternionFromAxisAngle<double>(Eigen::Vector3d::UnitZ(), pi / 6);
  const double elbow_angle = pi / 2;
  motion.LocalRotation(0, 2) = LocalRotationFromConfiguration(model.joint(2), &elbow_angle);
  // In the root frame: elbow at 0.3 (cos 30°, sin 30°, 0); the forearm points at 120°: hand = elbow + 0.25
  // (cos 120°, sin 120°, 0). World = R_y(90°) * p + (1, 0.5, -2), with R_y(90°) (x, y, z) = (z, y, -x).
  auto to_world = [](const Eigen::Vector3d& p) {
    return Eigen::Vector3d(p.z() + 1, p.y() + 0.5, -p.x() - 2);
  };
  const Eigen::Vector3d elbow_in_root(0.3 * std::cos(pi / 6), 0.3 * std::sin(pi / 6), 0);
  const Eigen::Vector3d hand_in_root =
      elbow_in_root + 0.25 * Eigen::Vector3d(std::cos(2 * pi / 3), std::sin(2 * pi / 3), 0);
  const auto positions = JointPositionsInWorld(model, motion, 0);
  EXPECT_LT((positions[2] - to_world(elbow_in_root)).norm(), kTolM);
  EXPECT_LT((positions[3] - to_world(hand_in_root)).norm(), kTolM);
  // The elbow marker sits 2 cm along the forearm's local +y, i.e. at 120° + 90° in the root's plane.
  const auto markers = MarkerPositionsInWorld(model, SegmentPosesInWorld(model, motion, 0));
  const Eigen::Vector3d elb_in_root =
      elbow_in_root + 0.02 * Eigen::Vector3d(std::cos(2 * pi / 3 + pi / 2), std::sin(2 * pi / 3 + pi / 2), 0);
  EXPECT_LT((markers[0] - to_world(elb_in_root)).norm(), kTolM);
}

TEST(ForwardKinematics, ConfigurationSizesFollowJointTypes) {
  const KinematicModel model = Arm();
  EXPECT_EQ(model.nq(), 7 + 4 + 1 + 0);
  EXPECT_EQ(model.nv(), 6 + 3 + 1 + 0);
  EXPECT_EQ(model.ConfigurationOffset(2), 11);
  EXPECT_EQ(model.TangentOffset(3), 10);
}

TEST(ForwardKinematics, UniversalJointAppliesFirstAxisThenSecond) {
  Joint joint = MakeJoint("wrist", 0, JointType::kUniversal);
  joint.axes = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ()};
  const double angles[2] = {0.4, -0.7};
  const Eigen::Quaterniond expected = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX())) *
                                      Eigen::Quaterniond(Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(LocalRotationFromConfiguration(joint, angles).isApprox(expected, 1e-14));
}

TEST(KinematicModel, RejectsParentAfterChild) {
  std::vector<Joint> joints(2);
  joints[0] = MakeJoint("root", -1, JointType::kFree);
  joints[1] = MakeJoint("a", 1, JointType::kBall);
  EXPECT_THROW(KinematicModel("bad", joints), std::invalid_argument);
}

TEST(KinematicModel, RejectsHingeWithoutAxis) {
  std::vector<Joint> joints(2);
  joints[0] = MakeJoint("root", -1, JointType::kFree);
  joints[1] = MakeJoint("knee", 0, JointType::kHinge);
  EXPECT_THROW(KinematicModel("bad", joints), std::invalid_argument);
}

TEST(KinematicModel, RejectsMarkerOnMissingSegment) {
  std::vector<Joint> joints(1);
  joints[0] = MakeJoint("root", -1, JointType::kFree);
  EXPECT_THROW(KinematicModel("bad", joints, {{"M", 3, {0, 0, 0}}}), std::invalid_argument);
}

TEST(ForwardKinematics, MotionWithOtherJointsIsRejected) {
  const KinematicModel model = Arm();
  const Motion motion({"root", "shoulder", "knee", "hand"}, 1, 100);
  EXPECT_THROW(JointPositionsInWorld(model, motion, 0), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
