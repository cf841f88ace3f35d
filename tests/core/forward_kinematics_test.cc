#include "core/forward_kinematics.h"

#include <functional>
#include <numbers>
#include <random>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "core/configuration.h"
#include "core/io/model_json.h"
#include "tests/core/test_chains.h"
#include "tests/testing/model_builders.h"
#include "tests/testing/test_data.h"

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

  // The same pose as a configuration: [root position, root quaternion x y z w, shoulder x y z w, elbow
  // angle].
  Eigen::VectorXd q(model.nq());
  q << 1, 0.5, -2, motion.LocalRotation(0, 0).coeffs(), motion.LocalRotation(0, 1).coeffs(), elbow_angle;
  const std::vector<Rigid3d> from_q = SegmentPosesInWorld(model, q);
  EXPECT_LT((from_q[2].translation - to_world(elbow_in_root)).norm(), kTolM);
  EXPECT_LT((from_q[3].translation - to_world(hand_in_root)).norm(), kTolM);
  EXPECT_LT((MarkerPositionsInWorld(model, from_q)[0] - to_world(elb_in_root)).norm(), kTolM);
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

// Jacobians of forward kinematics by ceres::Jet against central differences with step h. The error of a
// central difference is the truncation (h^2 / 6) |F'''| plus the rounding c eps |F| / h. Along one coordinate
// the marker positions are quadratic in a quaternion component (Eigen rotates by v + 2w (u x v) + 2u x (u x
// v) and composes bilinearly), linear in an offset, and trigonometric in an angle with |F'''| at most the
// lever arm (<= 1 m here): truncation <= 1.7e-11 m at h = 1e-5. Rounding: |F| <= 3 m, c ~ 10 operations along
// the chain, 10 * 2.2e-16 * 3 / 1e-5 = 7e-10 m. Their sum is below 1e-9 m per unit; the bound keeps a factor
// of 10 and is still far below the Jacobian's entries (0.01 to 1 m per unit), so a wrong derivative cannot
// pass.
constexpr double kStep = 1e-5;                // Radians, metres or quaternion units.
constexpr double kMaxDerivativeError = 1e-8;  // Metres per unit of the coordinate.

// The Jacobian of f at x by central differences.
Eigen::MatrixXd CentralDifferences(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f,
                                   const Eigen::VectorXd& x) {
  const int m = static_cast<int>(f(x).size());
  Eigen::MatrixXd jacobian(m, x.size());
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd plus = x, minus = x;
    plus[i] += kStep;
    minus[i] -= kStep;
    jacobian.col(i) = (f(plus) - f(minus)) / (2 * kStep);
  }
  return jacobian;
}

// All marker positions stacked, from q and parameters, in the scalar T.
template <typename T>
Eigen::Matrix<T, Eigen::Dynamic, 1> StackedMarkers(const KinematicModel& model,
                                                   const ModelParameters<T>& parameters, const T* q) {
  std::vector<Rigid3<T>> poses(model.NumJoints());
  ForwardKinematics(model, parameters, q, poses.data());
  Eigen::Matrix<T, Eigen::Dynamic, 1> out(3 * model.NumMarkers());
  for (int i = 0; i < model.NumMarkers(); ++i) {
    out.template segment<3>(3 * i) = MarkerPositionInWorld(model, parameters, i, poses.data());
  }
  return out;
}

template <int N>
Eigen::MatrixXd JetJacobian(const Eigen::Matrix<ceres::Jet<double, N>, Eigen::Dynamic, 1>& values) {
  Eigen::MatrixXd jacobian(values.size(), N);
  for (int r = 0; r < values.size(); ++r) jacobian.row(r) = values[r].v.transpose();
  return jacobian;
}

// x as Jets: variables (derivative i seeded in entry i) or constants.
enum class Seed { kVariables, kConstants };
template <int N>
std::vector<ceres::Jet<double, N>> ToJets(const Eigen::VectorXd& x, Seed seed) {
  std::vector<ceres::Jet<double, N>> jets;
  for (int i = 0; i < x.size(); ++i) {
    jets.push_back(seed == Seed::kVariables ? ceres::Jet<double, N>(x[i], i) : ceres::Jet<double, N>(x[i]));
  }
  return jets;
}

// The Jacobian of every marker with respect to q, by Jets (kNq = model.nq()) and by central differences.
template <int kNq>
void ExpectConfigurationJacobianMatches(const KinematicModel& model, unsigned seed) {
  ASSERT_EQ(model.nq(), kNq);
  using Jet = ceres::Jet<double, kNq>;
  std::mt19937 rng(seed);
  const Eigen::VectorXd q = testing::RandomConfiguration(model, rng);
  const std::vector<Jet> q_jet = ToJets<kNq>(q, Seed::kVariables);
  const Eigen::MatrixXd jet =
      JetJacobian<kNq>(StackedMarkers(model, ModelParameters<Jet>::FromModel(model), q_jet.data()));
  const auto parameters = ModelParameters<double>::FromModel(model);
  const Eigen::MatrixXd numeric = CentralDifferences(
      [&](const Eigen::VectorXd& x) { return StackedMarkers(model, parameters, x.data()); }, q);
  EXPECT_LT((jet - numeric).lpNorm<Eigen::Infinity>(), kMaxDerivativeError) << model.Name();
  EXPECT_GT(jet.lpNorm<Eigen::Infinity>(), 0.1) << model.Name();
}

TEST(ForwardKinematicsJet, DerivativesWithRespectToConfigurationMatchCentralDifferences) {
  ExpectConfigurationJacobianMatches<18>(testing::EveryJointTypeChain(), 11);
}

TEST(ForwardKinematicsJet, FullBodyDerivativesWithRespectToConfigurationMatchCentralDifferences) {
  // The project's body model (23 joints, 40 markers, nq = 59): the chains inverse kinematics will solve. Its
  // reach (<= 2 m) and depth (<= 8 joints) keep the bound's reasoning above: truncation <= 3.3e-11 m,
  // rounding <= 20 * 2.2e-16 * 3 / 1e-5 = 1.3e-9 m.
  ExpectConfigurationJacobianMatches<59>(
      ReadModelJson((testing::SourceRoot() / "data/models/fullbody.json").string()), 14);
}

TEST(ForwardKinematicsJet, DerivativesWithRespectToTangentMatchCentralDifferences) {
  // What a solver linearises: v -> markers(Integrate(q, v)) at v = 0, through the Jet-safe exp.
  const KinematicModel model = testing::EveryJointTypeChain();
  constexpr int kNv = 15;
  ASSERT_EQ(model.nv(), kNv);
  using Jet = ceres::Jet<double, kNv>;
  std::mt19937 rng(12);
  const Eigen::VectorXd q = testing::RandomConfiguration(model, rng);
  const std::vector<Jet> q_jet = ToJets<kNv>(q, Seed::kConstants);
  const std::vector<Jet> v_jet = ToJets<kNv>(Eigen::VectorXd::Zero(kNv), Seed::kVariables);
  std::vector<Jet> moved(model.nq());
  Integrate(model, q_jet.data(), v_jet.data(), moved.data());
  const Eigen::MatrixXd jet =
      JetJacobian<kNv>(StackedMarkers(model, ModelParameters<Jet>::FromModel(model), moved.data()));
  const auto parameters = ModelParameters<double>::FromModel(model);
  const Eigen::MatrixXd numeric = CentralDifferences(
      [&](const Eigen::VectorXd& v) {
        const Eigen::VectorXd qv = Integrate(model, q, v);
        return StackedMarkers(model, parameters, qv.data());
      },
      Eigen::VectorXd::Zero(kNv));
  EXPECT_LT((jet - numeric).lpNorm<Eigen::Infinity>(), kMaxDerivativeError);
  EXPECT_GT(jet.lpNorm<Eigen::Infinity>(), 0.1);
}

// Offsets as one vector: the joints' offset_in_parent, then the markers' offset_in_segment.
template <typename T>
ModelParameters<T> UnpackOffsets(const KinematicModel& model, const Eigen::Matrix<T, Eigen::Dynamic, 1>& x) {
  ModelParameters<T> parameters;
  for (int j = 0; j < model.NumJoints(); ++j)
    parameters.offset_in_parent.push_back(x.template segment<3>(3 * j));
  for (int i = 0; i < model.NumMarkers(); ++i) {
    parameters.offset_in_segment.push_back(x.template segment<3>(3 * (model.NumJoints() + i)));
  }
  return parameters;
}

TEST(ForwardKinematicsJet, DerivativesWithRespectToOffsetsMatchCentralDifferences) {
  // Subject calibration: every segment offset and every marker offset as parameters.
  const KinematicModel model = testing::EveryJointTypeChain();
  constexpr int kNumOffsets = 3 * (6 + 12);
  ASSERT_EQ(3 * (model.NumJoints() + model.NumMarkers()), kNumOffsets);
  using Jet = ceres::Jet<double, kNumOffsets>;
  std::mt19937 rng(13);
  const Eigen::VectorXd q = testing::RandomConfiguration(model, rng);
  Eigen::VectorXd offsets(kNumOffsets);
  for (int j = 0; j < model.NumJoints(); ++j) offsets.segment<3>(3 * j) = model.joint(j).offset_in_parent;
  for (int i = 0; i < model.NumMarkers(); ++i) {
    offsets.segment<3>(3 * (model.NumJoints() + i)) = model.marker(i).offset_in_segment;
  }
  const std::vector<Jet> offsets_jet = ToJets<kNumOffsets>(offsets, Seed::kVariables);
  const std::vector<Jet> q_jet = ToJets<kNumOffsets>(q, Seed::kConstants);
  const ModelParameters<Jet> parameters = UnpackOffsets(
      model, Eigen::Matrix<Jet, Eigen::Dynamic, 1>::Map(offsets_jet.data(), kNumOffsets).eval());
  ASSERT_TRUE(parameters.Fits(model));
  const Eigen::MatrixXd jet = JetJacobian<kNumOffsets>(StackedMarkers(model, parameters, q_jet.data()));
  const Eigen::MatrixXd numeric = CentralDifferences(
      [&](const Eigen::VectorXd& x) { return StackedMarkers(model, UnpackOffsets(model, x), q.data()); },
      offsets);
  EXPECT_LT((jet - numeric).lpNorm<Eigen::Infinity>(), kMaxDerivativeError);
  // A marker moves one for one with its own offset (turned by its segment's rotation: determinant 1), and the
  // free root's unused offset moves nothing.
  constexpr double kDeterminantTol = 1e-12;  // Of a product of unit quaternions' matrices: a few eps.
  const Eigen::Matrix3d own_offset = jet.block<3, 3>(0, 3 * model.NumJoints());
  EXPECT_NEAR(own_offset.determinant(), 1, kDeterminantTol);
  EXPECT_LT((own_offset.transpose() * own_offset - Eigen::Matrix3d::Identity()).norm(), kDeterminantTol);
  EXPECT_EQ(jet.leftCols<3>().lpNorm<Eigen::Infinity>(), 0);
}

}  // namespace
}  // namespace mocap
