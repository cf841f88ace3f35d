// The Ceres manifolds that kinematic_model.h names for configuration blocks: they read the blocks as this
// project stores them, and an inverse-kinematics solve over them converges to the true pose.
#include <random>
#include <vector>

#include <ceres/autodiff_manifold.h>
#include <ceres/ceres.h>
#include <ceres/manifold.h>
#include <ceres/manifold_test_utils.h>
#include <ceres/product_manifold.h>
#include <gtest/gtest.h>

#include "core/configuration.h"
#include "core/forward_kinematics.h"
#include "tests/core/marker_residuals.h"
#include "tests/core/test_chains.h"

namespace mocap {
namespace {

using testing::EveryJointTypeChain;
using testing::MarkerResiduals;
using testing::RandomConfiguration;
using testing::RandomRotation;
using testing::RandomTangent;

using testing::FreeJointManifold;

// One manifold step on unit quaternions: a few products, rounding by a few eps.
constexpr double kManifoldTol = 1e-14;  // Radians.

TEST(ConfigurationManifold, EigenQuaternionManifoldReadsABallBlockAsStored) {
  // Ceres' Plus(x, d) = exp(2 d) * x and Minus(y, x) = 0.5 R(x) Difference(x, y) (configuration.h). Both hold
  // only when the manifold reads the block in our order, x, y, z, w.
  std::mt19937 rng(21);
  const ceres::EigenQuaternionManifold manifold;
  const KinematicModel model = testing::SingleJoint(JointType::kBall);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Quaterniond x = RandomRotation(rng);
    const Eigen::Vector3d d = RandomTangent(model, rng, 0.3);
    Eigen::Quaterniond plus;
    ASSERT_TRUE(manifold.Plus(x.coeffs().data(), d.data(), plus.coeffs().data()));
    EXPECT_LT(plus.angularDistance(QuaternionFromRotationVector<double>(2 * d) * x), kManifoldTol);

    const Eigen::Quaterniond y = x * QuaternionFromRotationVector<double>(RandomTangent(model, rng, 0.5));
    Eigen::Vector3d minus;
    ASSERT_TRUE(manifold.Minus(y.coeffs().data(), x.coeffs().data(), minus.data()));
    const Eigen::VectorXd difference =
        Difference(model, Eigen::VectorXd(x.coeffs()), Eigen::VectorXd(y.coeffs()));
    EXPECT_LT((minus - 0.5 * (x * Eigen::Vector3d(difference))).norm(), kManifoldTol);
  }
}

TEST(ConfigurationManifold, ProductManifoldReadsAFreeBlockAsStored) {
  std::mt19937 rng(22);
  const FreeJointManifold manifold;
  ASSERT_EQ(manifold.AmbientSize(), ConfigurationSize(JointType::kFree));
  ASSERT_EQ(manifold.TangentSize(), TangentSize(JointType::kFree));
  const KinematicModel model = testing::SingleJoint(JointType::kFree);
  const Eigen::VectorXd x = RandomConfiguration(model, rng);
  const Eigen::VectorXd d = RandomTangent(model, rng, 0.3);
  Eigen::VectorXd plus(7);
  ASSERT_TRUE(manifold.Plus(x.data(), d.data(), plus.data()));
  EXPECT_LT((plus.head<3>() - (x.head<3>() + d.head<3>())).norm(), kManifoldTol);
  const Eigen::Quaterniond rotation = Eigen::Map<const Eigen::Quaterniond>(x.data() + 3);
  const Eigen::Vector3d angular = d.tail<3>();
  EXPECT_LT(Eigen::Map<const Eigen::Quaterniond>(plus.data() + 3)
                .angularDistance(QuaternionFromRotationVector<double>(2 * angular) * rotation),
            kManifoldTol);
}

TEST(ConfigurationManifold, InverseKinematicsOverTheNamedManifoldsFindsTheTruePose) {
  const KinematicModel model = EveryJointTypeChain();
  std::mt19937 rng(23);
  const Eigen::VectorXd truth = RandomConfiguration(model, rng, 1.5);
  const std::vector<Eigen::Vector3d> targets =
      MarkerPositionsInWorld(model, SegmentPosesInWorld(model, truth));
  // Start 0.3 rad (and 0.3 m) per tangent component away: up to 0.5 rad per joint.
  Eigen::VectorXd q = Integrate(model, truth, RandomTangent(model, rng, 0.3));

  auto* cost =
      new ceres::DynamicAutoDiffCostFunction<MarkerResiduals, 4>(new MarkerResiduals(model, targets));
  ceres::Problem problem;
  const std::vector<double*> blocks = testing::AddConfigurationBlocks(model, q.data(), cost);
  cost->SetNumResiduals(3 * model.NumMarkers());
  problem.AddResidualBlock(cost, nullptr, blocks);
  testing::SetConfigurationManifolds(model, q.data(), &problem);
  const ceres::Solver::Summary summary = testing::SolveNoiseFree(&problem);
  ASSERT_TRUE(summary.IsSolutionUsable()) << summary.BriefReport();

  // Noise-free targets: Gauss-Newton converges quadratically to the truth; the stopping tolerances (a last
  // step below 1e-14 relative) leave errors far below 1e-10, and markers 2 cm or more from each joint turn an
  // angle error e into a marker error of at least 0.02 e, so the 1e-12 m marker bound also holds the joints
  // to 5e-11 rad.
  constexpr double kMaxJointErrorRad = 1e-9;
  constexpr double kMaxMarkerErrorM = 1e-12;
  EXPECT_LT(Difference(model, truth, q).lpNorm<Eigen::Infinity>(), kMaxJointErrorRad)
      << summary.BriefReport();
  const std::vector<Eigen::Vector3d> solved = MarkerPositionsInWorld(model, SegmentPosesInWorld(model, q));
  for (int m = 0; m < model.NumMarkers(); ++m)
    EXPECT_LT((solved[m] - targets[m]).norm(), kMaxMarkerErrorM) << m;
  // The manifolds kept the quaternions on the unit sphere.
  EXPECT_NEAR(q.segment<4>(3).norm(), 1, kManifoldTol);
  EXPECT_NEAR(q.segment<4>(7).norm(), 1, kManifoldTol);
  EXPECT_NEAR(q.segment<4>(14).norm(), 1, kManifoldTol);
}

// Integrate and Difference of one joint type as the Plus and Minus of a Ceres manifold (Minus(y, x) = y ⊖ x =
// Difference(x, y)), with Jacobians by automatic differentiation: what a solver wanting this project's
// tangent would write.
template <JointType kType>
struct JointTypeManifold {
  template <typename T>
  bool Plus(const T* x, const T* delta, T* x_plus_delta) const {
    IntegrateJoint(kType, x, delta, x_plus_delta);
    return true;
  }
  template <typename T>
  bool Minus(const T* y, const T* x, T* y_minus_x) const {
    DifferenceJoint(kType, x, y, y_minus_x);
    return true;
  }
};

template <JointType kType>
void ExpectManifoldInvariants(std::mt19937& rng) {
  using namespace ceres;  // The invariant macro names its matchers and ceres::Vector unqualified.
  using Manifold = AutoDiffManifold<JointTypeManifold<kType>, ConfigurationSize(kType), TangentSize(kType)>;
  const Manifold manifold;
  const KinematicModel model = testing::SingleJoint(kType);
  for (int trial = 0; trial < 5; ++trial) {
    const Vector x = RandomConfiguration(model, rng);
    const Vector delta = RandomTangent(model, rng, 0.5);
    // y within pi of x, where Difference and Integrate are exact inverses in the ambient space too (Ceres
    // compares quaternions, not rotations).
    const Vector y = Integrate(model, x, RandomTangent(model, rng, 1.0));
    // The Jacobian checks compare with Ridders' extrapolated central differences, which reach ~1e-12 relative
    // on these smooth unit-scale functions (Ridders cancels the truncation terms h^2, h^4, ... and stops
    // where rounding, eps / h, takes over); the identities alone hold to ~1e-15.
    constexpr double kTolerance = 1e-10;
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, kTolerance);
  }
}

TEST(ConfigurationManifold, IntegrateAndDifferenceSatisfyCeresManifoldInvariants) {
  std::mt19937 rng(24);
  ExpectManifoldInvariants<JointType::kFree>(rng);
  ExpectManifoldInvariants<JointType::kBall>(rng);
  ExpectManifoldInvariants<JointType::kUniversal>(rng);
}

}  // namespace
}  // namespace mocap
