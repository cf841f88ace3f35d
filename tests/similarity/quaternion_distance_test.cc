#include "similarity/quaternion_distance.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "similarity/cost_matrix.h"
#include "similarity/pose_features.h"
#include "tests/similarity/synthetic_motion.h"

namespace mocap {
namespace {

constexpr double kRoundingTolerance = 1e-12;  // Sums of ~10 products of unit-quaternion components.

Eigen::VectorXd Uniform(const PoseFeatures& f) {
  return Eigen::VectorXd::Constant(f.NumJoints(), 1.0 / f.NumJoints());
}

TEST(QuaternionDistance, ZeroForEqualPosesAndIndifferentToQuaternionSign) {
  const KinematicModel model = testing::SmallBody();
  const Motion motion = testing::SmoothRandomMotion(model, 20, 3);
  Motion flipped = motion;
  for (int f = 0; f < motion.NumFrames(); ++f) {
    for (int j = 0; j < motion.NumJoints(); ++j) flipped.LocalRotation(f, j).coeffs() *= -1;
  }
  const PoseFeatures a = ComputePoseFeatures(model, motion), b = ComputePoseFeatures(model, flipped);
  const Eigen::VectorXd w = QuaternionDistanceWeights(a, Uniform(a), {});
  for (int f = 0; f < a.NumFrames(); ++f)
    EXPECT_NEAR(QuaternionDistance(a, f, b, f, w, {}), 0, kRoundingTolerance);
}

TEST(QuaternionDistance, ExcludesRootAndFixedJointsByDefault) {
  const KinematicModel model = testing::SmallBody();
  const PoseFeatures a = ComputePoseFeatures(model, testing::SmoothRandomMotion(model, 5, 3));
  const Eigen::VectorXd w = QuaternionDistanceWeights(a, Uniform(a), {});
  EXPECT_EQ(w[0], 0);                  // Root.
  EXPECT_EQ(w[a.NumJoints() - 1], 0);  // r_hand_end is kFixed.
  EXPECT_NEAR(w.sum(), 1, kRoundingTolerance);
  QuaternionDistanceOptions with_root;
  with_root.include_root = true;
  EXPECT_GT(QuaternionDistanceWeights(a, Uniform(a), with_root)[0], 0);
}

TEST(QuaternionDistance, InvariantToGlobalTranslationRotationAndScale) {
  const KinematicModel model = testing::SmallBody();
  const Motion ma = testing::SmoothRandomMotion(model, 40, 5), mb = testing::SmoothRandomMotion(model, 35, 6);
  // Moved: rotated about a tilted axis (not only y) and translated.
  const Rigid3d moved(Eigen::Quaterniond(Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, 1, -0.2).normalized())),
                      Eigen::Vector3d(4, -1, 2));
  const Motion mb_moved = testing::TransformMotion(mb, moved);
  // Scaled: every offset and the root path x 1.7.
  std::vector<Joint> joints = model.joints();
  for (Joint& j : joints) j.offset_in_parent *= 1.7;
  const KinematicModel big("big", joints);
  Motion mb_scaled = mb;
  for (int f = 0; f < mb.NumFrames(); ++f) mb_scaled.RootPositionInWorld(f) *= 1.7;
  const PoseFeatures a = ComputePoseFeatures(model, ma), b = ComputePoseFeatures(model, mb);
  const PoseFeatures b_moved = ComputePoseFeatures(model, mb_moved),
                     b_scaled = ComputePoseFeatures(big, mb_scaled);
  CostOptions options;
  options.measure = CostMeasure::kQuaternions;
  const CostMatrix c = ComputeCostMatrix(a, b, options);
  EXPECT_LE((ComputeCostMatrix(a, b_moved, options) - c).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE((ComputeCostMatrix(a, b_scaled, options) - c).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT(c.maxCoeff(), 0.01);  // The motions do differ, so the comparison above is not vacuous.
  // With the root included, a global rotation does change d^q.
  options.quaternions.include_root = true;
  EXPECT_GT((ComputeCostMatrix(a, b_moved, options) - ComputeCostMatrix(a, b, options)).cwiseAbs().maxCoeff(),
            1e-3);
}

TEST(QuaternionDistance, GeodesicVariantIsTheRotationAngleOverPi) {
  const KinematicModel model = testing::SmallBody();
  Motion ma(model.JointNames(), 1, 60), mb(model.JointNames(), 1, 60);
  const double angle = 0.8;
  mb.LocalRotation(0, 2) =
      Eigen::Quaterniond(Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 2, 3).normalized()));
  const PoseFeatures a = ComputePoseFeatures(model, ma), b = ComputePoseFeatures(model, mb);
  const Eigen::VectorXd w = QuaternionDistanceWeights(a, Uniform(a), {});
  QuaternionDistanceOptions geodesic;
  geodesic.geodesic = true;
  EXPECT_NEAR(QuaternionDistance(a, 0, b, 0, w, geodesic), w[2] * angle / std::numbers::pi,
              kRoundingTolerance);
  EXPECT_NEAR(QuaternionDistance(a, 0, b, 0, w, {}), w[2] * (1 - std::cos(angle / 2)), kRoundingTolerance);
}

TEST(QuaternionDistance, BlockKernelMatchesDefinitionOnOddShapes) {
  const KinematicModel model = testing::SmallBody();
  const PoseFeatures a = ComputePoseFeatures(model, testing::SmoothRandomMotion(model, 37, 8));
  const PoseFeatures b = ComputePoseFeatures(model, testing::SmoothRandomMotion(model, 301, 9));
  for (bool geodesic : {false, true}) {
    QuaternionDistanceOptions options;
    options.geodesic = geodesic;
    const Eigen::VectorXd w = QuaternionDistanceWeights(a, Uniform(a), options);
    CostMatrix block(37 - 3, 301 - 5);
    QuaternionDistanceBlock(a, b, w, options, 3, 37, 5, 301, block.data(), block.cols());
    for (int m = 3; m < 37; ++m) {
      for (int n = 5; n < 301; ++n) {
        ASSERT_NEAR(block(m - 3, n - 5), QuaternionDistance(a, m, b, n, w, options), kRoundingTolerance)
            << m << ", " << n;
      }
    }
  }
}

}  // namespace
}  // namespace mocap
