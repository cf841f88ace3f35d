#include "core/configuration.h"

#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "core/forward_kinematics.h"
#include "core/io/asf_amc.h"
#include "tests/core/test_chains.h"
#include "tests/testing/test_data.h"

namespace mocap {
namespace {

using testing::EveryJointTypeChain;
using testing::kEveryJointType;
using testing::MakeJoint;
using testing::RandomConfiguration;
using testing::RandomTangent;
using testing::SingleJoint;

// Round trips through Integrate/Difference and the Motion conversions take a few products of unit quaternions
// and one atan2 per rotation, each rounding by a few eps (2.2e-16) on numbers of magnitude <= pi: errors of
// order 1e-15 rad (and m). 1e-12 leaves a factor of ~1000 for the chains of products along a tree.
constexpr double kRoundTripTol = 1e-12;  // Radians or metres.
// Quaternion norms after Normalize: one division, a few eps.
constexpr double kUnitNormTol = 1e-15;

// The largest difference between two configurations, taking a quaternion and its negative as equal.
double MaxGap(const KinematicModel& model, const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double gap = 0;
  for (int j = 0; j < model.NumJoints(); ++j) {
    const JointType type = model.joint(j).type;
    const int start = model.ConfigurationOffset(j), size = ConfigurationSize(type);
    const int quaternion = type == JointType::kFree ? start + 3 : type == JointType::kBall ? start : -1;
    for (int i = start; i < start + size; ++i) {
      if (i == quaternion) {
        const Eigen::Vector4d qa = a.segment<4>(i), qb = b.segment<4>(i);
        gap =
            std::max(gap, std::min((qa - qb).lpNorm<Eigen::Infinity>(), (qa + qb).lpNorm<Eigen::Infinity>()));
        i += 3;
      } else {
        gap = std::max(gap, std::abs(a[i] - b[i]));
      }
    }
  }
  return gap;
}

std::vector<KinematicModel> ModelsOfEveryJointType() {
  std::vector<KinematicModel> models;
  for (JointType type : kEveryJointType) models.push_back(SingleJoint(type));
  models.push_back(EveryJointTypeChain());
  return models;
}

TEST(Configuration, NeutralIsTheRestPose) {
  const KinematicModel model = EveryJointTypeChain();
  const Eigen::VectorXd q = Neutral(model);
  ASSERT_EQ(q.size(), model.nq());
  // The free root: position 0, quaternion x, y, z, w = 0, 0, 0, 1; the shoulder's ball quaternion follows.
  EXPECT_EQ(q.segment<7>(0), (Eigen::Matrix<double, 7, 1>() << 0, 0, 0, 0, 0, 0, 1).finished());
  EXPECT_EQ(q.segment<4>(7), Eigen::Vector4d(0, 0, 0, 1));
  const std::vector<Rigid3d> from_q = SegmentPosesInWorld(model, q);
  const std::vector<Rigid3d> from_motion = SegmentPosesInWorld(model, Motion(model.JointNames(), 1, 100), 0);
  for (int j = 0; j < model.NumJoints(); ++j) {
    EXPECT_LT((from_q[j].translation - from_motion[j].translation).norm(), kRoundTripTol) << j;
    EXPECT_LT(from_q[j].rotation.angularDistance(from_motion[j].rotation), kRoundTripTol) << j;
  }
}

TEST(Configuration, NormalizeMakesQuaternionsUnitAndLeavesTheRest) {
  const KinematicModel model = EveryJointTypeChain();
  std::mt19937 rng(1);
  const Eigen::VectorXd unit = RandomConfiguration(model, rng);
  Eigen::VectorXd q = unit;
  q.segment<4>(3) *= 3.5;   // The root's quaternion.
  q.segment<4>(7) *= -0.2;  // The shoulder's, also flipped.
  Normalize(model, &q);
  EXPECT_NEAR(q.segment<4>(3).norm(), 1, kUnitNormTol);
  EXPECT_NEAR(q.segment<4>(7).norm(), 1, kUnitNormTol);
  EXPECT_LT(MaxGap(model, q, unit), kRoundTripTol);
  EXPECT_EQ(q.head<3>(), unit.head<3>());            // The root position, untouched.
  EXPECT_EQ(q.segment<3>(11), unit.segment<3>(11));  // Elbow and wrist angles, untouched.
}

TEST(Configuration, NormalizeRejectsZeroQuaternionAndWrongSize) {
  const KinematicModel model = EveryJointTypeChain();
  Eigen::VectorXd q = Neutral(model);
  q.segment<4>(7).setZero();
  EXPECT_THROW(Normalize(model, &q), std::invalid_argument);
  Eigen::VectorXd short_q = Eigen::VectorXd::Zero(model.nq() - 1);
  EXPECT_THROW(Normalize(model, &short_q), std::invalid_argument);
}

TEST(Configuration, DifferenceInvertsIntegrateForEveryJointType) {
  // Rotations of the tangent below pi (components within 1.5 rad: at most 2.6 rad), where Difference is the
  // exact inverse.
  std::mt19937 rng(2);
  for (const KinematicModel& model : ModelsOfEveryJointType()) {
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd q = RandomConfiguration(model, rng);
      const Eigen::VectorXd v = RandomTangent(model, rng, 1.5);
      const Eigen::VectorXd back = Difference(model, q, Integrate(model, q, v));
      EXPECT_LT((back - v).lpNorm<Eigen::Infinity>(), kRoundTripTol)
          << model.joint(model.NumJoints() - 1).name;
    }
  }
}

TEST(Configuration, IntegrateInvertsDifferenceForEveryJointType) {
  std::mt19937 rng(3);
  for (const KinematicModel& model : ModelsOfEveryJointType()) {
    for (int trial = 0; trial < 50; ++trial) {
      const Eigen::VectorXd q0 = RandomConfiguration(model, rng);
      const Eigen::VectorXd q1 = RandomConfiguration(model, rng);
      EXPECT_LT(MaxGap(model, Integrate(model, q0, Difference(model, q0, q1)), q1), kRoundTripTol);
    }
  }
}

TEST(Configuration, DifferenceOfAConfigurationWithItselfIsZeroUpToQuaternionSign) {
  const KinematicModel model = EveryJointTypeChain();
  std::mt19937 rng(4);
  const Eigen::VectorXd q = RandomConfiguration(model, rng);
  Eigen::VectorXd negated = q;
  negated.segment<4>(3) *= -1;
  negated.segment<4>(7) *= -1;
  EXPECT_LT(Difference(model, q, q).lpNorm<Eigen::Infinity>(), kRoundTripTol);
  EXPECT_LT(Difference(model, q, negated).lpNorm<Eigen::Infinity>(), kRoundTripTol);
  EXPECT_LT(MaxGap(model, Integrate(model, q, Eigen::VectorXd::Zero(model.nv())), q), kRoundTripTol);
}

TEST(Configuration, IntegrateTurnsInTheJointFrameAndMovesTheRootInTheWorld) {
  const KinematicModel model = SingleJoint(JointType::kFree);
  std::mt19937 rng(5);
  const Eigen::VectorXd q = RandomConfiguration(model, rng);
  Eigen::VectorXd v(6);
  v << 0.1, -0.2, 0.3, 0.4, -0.5, 0.6;
  const Eigen::VectorXd q1 = Integrate(model, q, v);
  EXPECT_LT((q1.head<3>() - (q.head<3>() + v.head<3>())).norm(), kRoundTripTol);
  const Eigen::Vector3d angular = v.tail<3>();
  // Right (local) perturbation: R(q1) = R(q) * exp(angular), with Eigen's angle-axis as the reference exp.
  const Eigen::Quaterniond expected =
      Eigen::Quaterniond(Eigen::Map<const Eigen::Quaterniond>(q.data() + 3)) *
      Eigen::Quaterniond(Eigen::AngleAxisd(angular.norm(), angular.normalized()));
  EXPECT_LT(Eigen::Map<const Eigen::Quaterniond>(q1.data() + 3).angularDistance(expected), kRoundTripTol);
}

TEST(Configuration, SizesAreChecked) {
  const KinematicModel model = EveryJointTypeChain();
  const Eigen::VectorXd q = Neutral(model);
  EXPECT_THROW(Integrate(model, q, Eigen::VectorXd::Zero(model.nv() + 1)), std::invalid_argument);
  EXPECT_THROW(Difference(model, q, Eigen::VectorXd::Zero(model.nq() - 1)), std::invalid_argument);
  EXPECT_THROW(SegmentPosesInWorld(model, Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

// Jet-safety at the identity: exp and log must have their exact derivatives (0.5 I and 2 I on the vector
// part) where the rotation vector is zero, the point every solver step linearises at.
TEST(RotationVector, DerivativesAtTheIdentityAreExact) {
  using Jet = ceres::Jet<double, 3>;
  constexpr double kDerivativeTol = 1e-15;
  const Eigen::Matrix<Jet, 3, 1> zero(Jet(0, 0), Jet(0, 1), Jet(0, 2));
  const Eigen::Quaternion<Jet> q = QuaternionFromRotationVector(zero);
  EXPECT_LT(q.w().v.norm(), kDerivativeTol);
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT((q.vec()[i].v - 0.5 * Eigen::Vector3d::Unit(i)).norm(), kDerivativeTol);
  }
  const Eigen::Matrix<Jet, 3, 1> back = RotationVectorFromQuaternion(q);
  for (int i = 0; i < 3; ++i) EXPECT_LT((back[i].v - Eigen::Vector3d::Unit(i)).norm(), kDerivativeTol);
}

TEST(RotationVector, LogInvertsExpUpToPi) {
  std::mt19937 rng(6);
  std::normal_distribution<double> normal;
  for (double angle : {0.0, 1e-9, 1e-6, 1e-5, 1.1e-5, 0.3, 2.0, 3.1}) {
    const Eigen::Vector3d axis = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    const Eigen::Vector3d v = angle * axis;
    const Eigen::Quaterniond q = QuaternionFromRotationVector(v);
    EXPECT_NEAR(q.norm(), 1, kUnitNormTol) << angle;
    EXPECT_LT(q.angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis))), kRoundTripTol) << angle;
    EXPECT_LT((RotationVectorFromQuaternion(q) - v).norm(), kRoundTripTol) << angle;
    // -q is the same rotation: the same rotation vector.
    EXPECT_LT((RotationVectorFromQuaternion(Eigen::Quaterniond(-q.coeffs())) - v).norm(), kRoundTripTol)
        << angle;
  }
}

TEST(ConfigurationMotion, RoundTripIsExactForEveryJointType) {
  std::mt19937 rng(7);
  for (const KinematicModel& model : ModelsOfEveryJointType()) {
    for (int trial = 0; trial < 20; ++trial) {
      const Eigen::VectorXd q = RandomConfiguration(model, rng);
      Motion motion(model.JointNames(), 2, 100);
      MotionFrameFromConfiguration(model, q, 1, &motion);
      const ConfigurationFromMotion back = ConfigurationFromMotionFrame(model, motion, 1);
      EXPECT_LT(MaxGap(model, back.q, q), kRoundTripTol);
      EXPECT_LT(back.MaxResidualAngleRad(), kRoundTripTol);
      EXPECT_EQ(back.root_position_residual_m, 0);
      // Both forms of the pose give the same segments.
      const std::vector<Rigid3d> from_q = SegmentPosesInWorld(model, q);
      const std::vector<Rigid3d> from_motion = SegmentPosesInWorld(model, motion, 1);
      for (int j = 0; j < model.NumJoints(); ++j) {
        EXPECT_LT((from_q[j].translation - from_motion[j].translation).norm(), kRoundTripTol);
        EXPECT_LT(from_q[j].rotation.angularDistance(from_motion[j].rotation), kRoundTripTol);
      }
    }
  }
}

TEST(ConfigurationMotion, HingeTakesTheTwistAndReportsTheSwing) {
  // Rz(theta) Rx(phi) on a hinge about z: the nearest rotation about z is Rz(theta), the rest Rx(phi).
  KinematicModel model("knee", {[] {
                         Joint j = MakeJoint("knee", -1, JointType::kHinge);
                         j.axes = {Eigen::Vector3d::UnitZ()};
                         return j;
                       }()});
  const double theta = 2.5, phi = -0.4;
  Motion motion(model.JointNames(), 1, 100);
  motion.LocalRotation(0, 0) =
      Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX());
  const ConfigurationFromMotion projection = ConfigurationFromMotionFrame(model, motion, 0);
  EXPECT_NEAR(projection.q[0], theta, kRoundTripTol);
  EXPECT_NEAR(projection.residual_angle_rad[0], std::abs(phi), kRoundTripTol);
  // A rotation past pi comes back wrapped into [-pi, pi].
  motion.LocalRotation(0, 0) = Eigen::AngleAxisd(4.0, Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(ConfigurationFromMotionFrame(model, motion, 0).q[0], 4.0 - 2 * std::numbers::pi, kRoundTripTol);
}

KinematicModel UniversalJoint(const Eigen::Vector3d& axis0, const Eigen::Vector3d& axis1) {
  Joint joint = MakeJoint("wrist", -1, JointType::kUniversal);
  joint.axes = {axis0.normalized(), axis1.normalized()};
  return KinematicModel("wrist", {joint});
}

TEST(ConfigurationMotion, UniversalRecoversExactProductsOnBothTaitBryanBranches) {
  // (0.3, 2.0): the second angle past pi/2 is the second Tait-Bryan branch; oblique axes need the refinement.
  for (const Eigen::Vector3d& axis1 : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0.5, 0, 1)}) {
    const KinematicModel model = UniversalJoint(Eigen::Vector3d::UnitX(), axis1);
    for (const Eigen::Vector2d& angles : {Eigen::Vector2d(0.3, 2.0), Eigen::Vector2d(-2.8, -0.9)}) {
      Motion motion(model.JointNames(), 1, 100);
      motion.LocalRotation(0, 0) = LocalRotationFromConfiguration(model.joint(0), angles.data());
      const ConfigurationFromMotion projection = ConfigurationFromMotionFrame(model, motion, 0);
      EXPECT_LT((projection.q - angles).norm(), kRoundTripTol)
          << axis1.transpose() << " " << angles.transpose();
      EXPECT_LT(projection.residual_angle_rad[0], kRoundTripTol);
    }
  }
}

TEST(ConfigurationMotion, UniversalResidualIsALocalMinimumBelowTheDroppedAngle) {
  const KinematicModel model = UniversalJoint(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());
  const Joint& joint = model.joint(0);
  const double psi = 0.25;  // A rotation about the third axis x cross z = -y, which the joint cannot hold.
  const double angles[2] = {0.7, -0.5};
  Motion motion(model.JointNames(), 1, 100);
  const Eigen::Quaterniond rotation = LocalRotationFromConfiguration(joint, angles) *
                                      Eigen::Quaterniond(Eigen::AngleAxisd(psi, -Eigen::Vector3d::UnitY()));
  motion.LocalRotation(0, 0) = rotation;
  const ConfigurationFromMotion projection = ConfigurationFromMotionFrame(model, motion, 0);
  const double residual = projection.residual_angle_rad[0];
  // Dropping psi alone leaves a residual of psi; the projection does at least as well, and the reported
  // residual is the angle between the motion's rotation and the joint's.
  EXPECT_GT(residual, 0.1);
  EXPECT_LE(residual, psi + kRoundTripTol);
  EXPECT_NEAR(residual, rotation.angularDistance(LocalRotationFromConfiguration(joint, projection.q.data())),
              kRoundTripTol);
  // No step of 1e-4 rad in either angle gets nearer: a stationary point, where the first-order change is
  // zero and the second-order one, of order (1e-4)^2 = 1e-8 rad, must not be negative.
  constexpr double kStepRad = 1e-4;
  for (int i = 0; i < 2; ++i) {
    for (double sign : {-1.0, 1.0}) {
      Eigen::Vector2d moved = projection.q;
      moved[i] += sign * kStepRad;
      EXPECT_GE(rotation.angularDistance(LocalRotationFromConfiguration(joint, moved.data())),
                residual - kRoundTripTol);
    }
  }
}

TEST(ConfigurationMotion, FixedJointAndFixedBaseReportWhatTheyCannotHold) {
  std::vector<Joint> joints = {MakeJoint("base", -1, JointType::kBall, {0.5, 1, 0}),
                               MakeJoint("tool", 0, JointType::kFixed, {0.1, 0, 0})};
  const KinematicModel model("arm", joints);
  Motion motion(model.JointNames(), 1, 100);
  motion.RootPositionInWorld(0) = {0.5, 1.3, 0.4};
  motion.LocalRotation(0, 1) = Eigen::AngleAxisd(0.2, Eigen::Vector3d(0, 0.6, 0.8));
  const ConfigurationFromMotion projection = ConfigurationFromMotionFrame(model, motion, 0);
  EXPECT_NEAR(projection.residual_angle_rad[1], 0.2, kRoundTripTol);
  EXPECT_NEAR(projection.root_position_residual_m, 0.5, kRoundTripTol);
  // Back to a motion: the fixed base sits at its offset, the fixed joint at the identity.
  Motion back(model.JointNames(), 1, 100);
  MotionFrameFromConfiguration(model, projection.q, 0, &back);
  EXPECT_EQ(back.RootPositionInWorld(0), Eigen::Vector3d(0.5, 1, 0));
  EXPECT_EQ(back.LocalRotation(0, 1).coeffs(), Eigen::Quaterniond::Identity().coeffs());
}

TEST(ConfigurationMotion, MotionWithOtherJointsIsRejected) {
  const KinematicModel model = EveryJointTypeChain();
  Motion motion({"a", "b"}, 1, 100);
  EXPECT_THROW(ConfigurationFromMotionFrame(model, motion, 0), std::invalid_argument);
  EXPECT_THROW(MotionFrameFromConfiguration(model, Neutral(model), 0, &motion), std::invalid_argument);
}

// Real data: the CMU importer turns 1- and 2-dof bones into hinge and universal joints and their AMC angles
// into rotations about the joints' axes, so every frame must be a configuration of its skeleton: projections
// with no residual, and forward kinematics of the configurations equal to that of the motion. A mismatch of
// axes, of the universal joints' order or of the quaternion order shows here as residuals of whole degrees.
TEST(ConfigurationMotion, CmuAsfAmcFramesAreConfigurationsOfTheirSkeleton) {
  MOCAP_TEST_DATA_PATH(asf, "motion/cmu-35-asfamc/35.asf");
  MOCAP_TEST_DATA_PATH(amc, "motion/cmu-35-asfamc/35_01.amc");
  const MotionFile file = ReadAsfAmc(asf, amc);
  const KinematicModel& model = file.model;
  int num_hinges = 0, num_universals = 0;
  for (const Joint& joint : model.joints()) {
    num_hinges += joint.type == JointType::kHinge;
    num_universals += joint.type == JointType::kUniversal;
  }
  ASSERT_GT(num_hinges, 0);
  ASSERT_GT(num_universals, 0);
  double max_residual_rad = 0, max_position_gap_m = 0;
  for (int f = 0; f < file.motion.NumFrames(); ++f) {
    const ConfigurationFromMotion projection = ConfigurationFromMotionFrame(model, file.motion, f);
    max_residual_rad = std::max(max_residual_rad, projection.MaxResidualAngleRad());
    const std::vector<Rigid3d> from_q = SegmentPosesInWorld(model, projection.q);
    const std::vector<Rigid3d> from_motion = SegmentPosesInWorld(model, file.motion, f);
    for (int j = 0; j < model.NumJoints(); ++j) {
      max_position_gap_m =
          std::max(max_position_gap_m, (from_q[j].translation - from_motion[j].translation).norm());
    }
  }
  EXPECT_LT(max_residual_rad, kRoundTripTol);
  EXPECT_LT(max_position_gap_m, kRoundTripTol);
  std::cout << "CMU 35_01, " << file.motion.NumFrames() << " frames: max projection residual "
            << max_residual_rad << " rad, max joint position gap " << max_position_gap_m << " m\n";
}

}  // namespace
}  // namespace mocap
