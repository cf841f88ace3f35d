#include "similarity/cost_matrix.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "similarity/pose_features.h"
#include "tests/similarity/synthetic_motion.h"

namespace mocap {
namespace {

// Largest |fast - reference| relative to the reference cell (floored at 1e-3 of the matrix's largest cost, so
// that near-zero cells are judged against the scale of the sums they are differences of).
double MaxRelativeError(const CostMatrix& fast, const CostMatrix& reference) {
  const double floor = 1e-3 * reference.cwiseAbs().maxCoeff();
  double worst = 0;
  for (Eigen::Index i = 0; i < fast.rows(); ++i) {
    for (Eigen::Index j = 0; j < fast.cols(); ++j) {
      worst = std::max(worst,
                       std::abs(fast(i, j) - reference(i, j)) / std::max(std::abs(reference(i, j)), floor));
    }
  }
  return worst;
}

struct Pair {
  KinematicModel model = testing::SmallBody();
  PoseFeatures a = ComputePoseFeatures(model, testing::SmoothRandomMotion(model, 83, 21));
  PoseFeatures b = ComputePoseFeatures(model, testing::SmoothRandomMotion(model, 61, 22));
};

TEST(CostMatrix, FastPointsEqualBruteForceForSeveralWindowsAndUnequalLengths) {
  constexpr double kMaxRelativeError = 1e-9;  // The bound; rounding measures about 1e-13.
  const Pair p;
  CostOptions options;
  options.measure = CostMeasure::kPoints;
  options.block_rows = 16;  // Several blocks, the last one partial.
  options.joint_weights = Eigen::VectorXd::LinSpaced(p.a.NumJoints(), 1, 3);  // Non-uniform.
  for (int rho : {0, 1, 5, 10}) {
    options.points.window_radius = rho;
    const CostMatrix fast = ComputeCostMatrix(p.a, p.b, options);
    const CostMatrix slow = ComputeCostMatrixBruteForce(p.a, p.b, options);
    ASSERT_EQ(fast.rows(), 83);
    ASSERT_EQ(fast.cols(), 61);
    EXPECT_LE(MaxRelativeError(fast, slow), kMaxRelativeError) << "rho " << rho;
    EXPECT_GT(slow.minCoeff(), 0);
  }
}

TEST(CostMatrix, NormalisedPointVariantsEqualBruteForce) {
  constexpr double kMaxRelativeError = 1e-9;
  const Pair p;
  CostOptions options;
  options.measure = CostMeasure::kPoints;
  options.points.window_radius = 3;
  options.points.divide_by_window_size = true;
  options.points.square_root = true;
  EXPECT_LE(
      MaxRelativeError(ComputeCostMatrix(p.a, p.b, options), ComputeCostMatrixBruteForce(p.a, p.b, options)),
      kMaxRelativeError);
}

TEST(CostMatrix, FastQuaternionsEqualBruteForce) {
  constexpr double kMaxAbsoluteError = 1e-12;  // d^q in [0, 1], sums of ~10 terms.
  const Pair p;
  CostOptions options;
  options.measure = CostMeasure::kQuaternions;
  EXPECT_LE((ComputeCostMatrix(p.a, p.b, options) - ComputeCostMatrixBruteForce(p.a, p.b, options))
                .cwiseAbs()
                .maxCoeff(),
            kMaxAbsoluteError);
}

TEST(CostMatrix, SelfSimilarityIsSymmetricWithZeroDiagonal) {
  const Pair p;
  for (CostMeasure measure : {CostMeasure::kPoints, CostMeasure::kQuaternions}) {
    CostOptions options;
    options.measure = measure;
    options.block_rows = 10;
    const CostMatrix s = ComputeSelfSimilarityMatrix(p.a, options);
    EXPECT_EQ(s, s.transpose()) << CostMeasureName(measure);
    // The diagonal is computed, not set: a difference of sums of ~10 m^2, so rounding leaves ~1e-14.
    EXPECT_LE(s.diagonal().cwiseAbs().maxCoeff(), 1e-12 * std::max(1.0, s.maxCoeff()))
        << CostMeasureName(measure);
    // The upper triangle equals the cross matrix of the motion with itself.
    const CostMatrix c = ComputeCostMatrix(p.a, p.a, options);
    EXPECT_LE((s - c).cwiseAbs().maxCoeff(), 1e-9 * c.maxCoeff()) << CostMeasureName(measure);
  }
}

TEST(CostMatrix, PointsInvariantToTranslationAndRotationAboutYButNotToTilt) {
  const Pair p;
  const Motion mb = testing::SmoothRandomMotion(p.model, 61, 22);
  const Rigid3d turned(testing::RotationY(2.3), Eigen::Vector3d(3, 0, -2));
  const Rigid3d tilted(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX())),
                       Eigen::Vector3d::Zero());
  CostOptions options;
  options.measure = CostMeasure::kPoints;
  const CostMatrix c = ComputeCostMatrix(p.a, p.b, options);
  const CostMatrix c_turned =
      ComputeCostMatrix(p.a, ComputePoseFeatures(p.model, testing::TransformMotion(mb, turned)), options);
  const CostMatrix c_tilted =
      ComputeCostMatrix(p.a, ComputePoseFeatures(p.model, testing::TransformMotion(mb, tilted)), options);
  EXPECT_LE((c_turned - c).cwiseAbs().maxCoeff(), 1e-9 * c.maxCoeff());
  EXPECT_GT((c_tilted - c).cwiseAbs().maxCoeff(), 1e-2 * c.maxCoeff());
}

TEST(CostMatrix, ParallelEqualsSerialBitForBit) {
  const Pair p;
  for (CostMeasure measure : {CostMeasure::kPoints, CostMeasure::kQuaternions}) {
    CostOptions options;
    options.measure = measure;
    options.block_rows = 8;
    const CostMatrix parallel = ComputeCostMatrix(p.a, p.b, options);
    options.parallel = false;
    EXPECT_EQ(parallel, ComputeCostMatrix(p.a, p.b, options));
  }
}

TEST(CostMatrix, LocalCostBlocksEqualTheMatrix) {
  const Pair p;
  CostOptions options;
  options.measure = CostMeasure::kPoints;
  const CostMatrix c = ComputeCostMatrix(p.a, p.b, options);
  const auto cost = MakeLocalCost(p.a, p.b, options);
  CostMatrix block(7, 11);
  cost->Block(40, 47, 13, 24, block.data(), block.cols());
  EXPECT_LE((block - c.block(40, 13, 7, 11)).cwiseAbs().maxCoeff(), 1e-9 * c.maxCoeff());
}

TEST(CostMatrix, RejectsDifferentSkeletonsEmptyMotionsAndBadWeights) {
  const Pair p;
  PoseFeatures renamed = p.b;
  renamed.joint_names[3] = "left_shoulder";
  try {
    ComputeCostMatrix(p.a, renamed, {});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("left_shoulder"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("l_shoulder"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ComputePoseFeatures(p.model, Motion(p.model.JointNames(), 0, 60)), std::invalid_argument);
  CostOptions options;
  options.joint_weights = Eigen::VectorXd::Zero(p.a.NumJoints());
  EXPECT_THROW(ComputeCostMatrix(p.a, p.b, options), std::invalid_argument);
}

TEST(CostMatrix, NaNInAMotionIsAClearError) {
  const Pair p;
  Motion m = testing::SmoothRandomMotion(p.model, 10, 1);
  m.RootPositionInWorld(4).x() = std::numeric_limits<double>::quiet_NaN();
  try {
    ComputePoseFeatures(p.model, m);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("frame 4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace mocap
