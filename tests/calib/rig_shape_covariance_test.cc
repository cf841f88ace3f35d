#include "calib/rig_shape_covariance.h"

#include <random>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include "core/rotation_vector.h"
#include "tests/calib/calibration_session.h"

namespace mocap {
namespace {

// Cameras on a ring of radius 5 m at two heights, looking at the middle of the volume.
std::vector<Rigid3d> Ring(int n) {
  std::vector<Rigid3d> poses;
  for (int k = 0; k < n; ++k) {
    const double azimuth = 2 * M_PI * k / n;
    const Eigen::Vector3d centre(5 * std::cos(azimuth), k % 2 ? 2.6 : 1.2, 5 * std::sin(azimuth));
    poses.push_back(testing::CamFromWorldLookingAt(centre, Eigen::Vector3d(0, 0.9, 0)));
  }
  return poses;
}

Eigen::Vector3d Centre(const Rigid3d& cam_from_world) {
  return -(cam_from_world.rotation.conjugate() * cam_from_world.translation);
}

// A random covariance of 6n pose parameters: correlated, with the scale of a calibration's (0.5 mm and
// 0.01 degrees), and the first camera held (the usual gauge).
Eigen::MatrixXd RandomPoseCovariance(int n, std::mt19937& random) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd factor(6 * n, 6 * n);
  for (int r = 0; r < 6 * n; ++r)
    for (int c = 0; c < 6 * n; ++c) factor(r, c) = normal(random) * ((r % 6) < 3 ? 2e-4 : 5e-4);
  factor.topRows<6>().setZero();
  return factor * factor.transpose() / (6 * n);
}

TEST(RigShapeCovariance, ARigidMotionOfTheWholeRigLeavesNoUncertainty) {
  const std::vector<Rigid3d> poses = Ring(8);
  const int n = static_cast<int>(poses.size());
  // The state's motion under a rigid motion of the world (tau, omega) about the origin: dC = tau + omega x
  // C, w = -R omega; a covariance that is only such motions is all gauge.
  Eigen::MatrixXd gauge(6 * n, 6);
  for (int k = 0; k < n; ++k) {
    gauge.block<3, 3>(6 * k, 0).setZero();
    gauge.block<3, 3>(6 * k, 3) = -poses[k].RotationMatrix();
    gauge.block<3, 3>(6 * k + 3, 0).setIdentity();
    gauge.block<3, 3>(6 * k + 3, 3) = -CrossMatrix(Centre(poses[k]));
  }
  Eigen::Matrix<double, 6, 6> motion = Eigen::Matrix<double, 6, 6>::Random();
  motion = motion * motion.transpose() * 1e-6;
  const RigShapeCovariance shape = RigShapeCovarianceOf(poses, gauge * motion * gauge.transpose());
  ASSERT_EQ(shape.NumCameras(), n);
  // The input's SDs are about 1e-3 (m and rad); what is left is rounding.
  for (int k = 0; k < n; ++k) {
    EXPECT_LT(LargestAxisSd(shape.Camera(k).centre), 1e-10);
    EXPECT_LT(LargestAxisSd(shape.Camera(k).rotation), 1e-10);
  }
}

// The stated covariance is that of the errors left after the best rigid alignment of the centres: draw
// perturbed rigs, align each one's centres to the unperturbed ones (Umeyama, no scale), and compare the
// sample covariance of what is left with the stated one.
TEST(RigShapeCovariance, IsTheCovarianceOfTheErrorsLeftByTheBestRigidAlignment) {
  std::mt19937 random(7);
  const std::vector<Rigid3d> poses = Ring(6);
  const int n = static_cast<int>(poses.size());
  const Eigen::MatrixXd covariance = RandomPoseCovariance(n, random);
  const RigShapeCovariance shape = RigShapeCovarianceOf(poses, covariance);
  // A square root of the covariance, which is singular (the held camera): V sqrt(D).
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(covariance);
  const Eigen::MatrixXd factor =
      eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0).cwiseSqrt().asDiagonal();
  constexpr int kDraws = 20000;
  std::normal_distribution<double> normal;
  Eigen::Matrix3Xd truth(3, n);
  for (int k = 0; k < n; ++k) truth.col(k) = Centre(poses[k]);
  std::vector<Eigen::Matrix<double, 6, 6>> sample(n, Eigen::Matrix<double, 6, 6>::Zero());
  for (int d = 0; d < kDraws; ++d) {
    Eigen::VectorXd z(6 * n);
    for (int i = 0; i < 6 * n; ++i) z(i) = normal(random);
    const Eigen::VectorXd x = factor * z;
    std::vector<Eigen::Quaterniond> rotations(n);
    Eigen::Matrix3Xd centres(3, n);
    for (int k = 0; k < n; ++k) {
      rotations[k] = QuaternionFromRotationVector(Eigen::Vector3d(x.segment<3>(6 * k))) * poses[k].rotation;
      centres.col(k) = truth.col(k) + x.segment<3>(6 * k + 3);
    }
    // Dynamic rows: Eigen::umeyama on 3 x N blocks trips a GCC 12 -Warray-bounds false positive.
    const Eigen::Matrix4d aligned_from_drawn =
        Eigen::umeyama(Eigen::MatrixXd(centres), Eigen::MatrixXd(truth), false);
    const Eigen::Matrix3d rotation = aligned_from_drawn.topLeftCorner<3, 3>();
    for (int k = 0; k < n; ++k) {
      // cam_from_aligned = cam_from_drawn * drawn_from_aligned: its rotation R_k' rotation^T.
      const Eigen::Quaterniond aligned = rotations[k] * Eigen::Quaterniond(rotation.transpose());
      const Eigen::Vector3d w =
          RotationVectorFromQuaternion(Eigen::Quaterniond(aligned * poses[k].rotation.conjugate()));
      const Eigen::Vector3d centre_in_truth =
          rotation * centres.col(k) + aligned_from_drawn.topRightCorner<3, 1>();
      Eigen::Matrix<double, 6, 1> left;
      left.head<3>() = w;
      left.tail<3>() = centre_in_truth - truth.col(k);
      sample[k] += left * left.transpose() / kDraws;
    }
  }
  for (int k = 0; k < n; ++k) {
    // A sample covariance of 20000 draws is within a few percent of the truth: an element's SD is about
    // sqrt(2 / N) = 1% of the block's largest, so a bound of 10% of it is about 10 SD.
    const Eigen::Matrix3d centre = sample[k].bottomRightCorner<3, 3>();
    const Eigen::Matrix3d rotation = sample[k].topLeftCorner<3, 3>();
    const CameraPoseCovariance stated = shape.Camera(k);
    EXPECT_LT((centre - stated.centre).cwiseAbs().maxCoeff(), 0.1 * stated.centre.cwiseAbs().maxCoeff())
        << "camera " << k << "\nsample\n"
        << centre << "\nstated\n"
        << stated.centre;
    EXPECT_LT((rotation - stated.rotation).cwiseAbs().maxCoeff(), 0.1 * stated.rotation.cwiseAbs().maxCoeff())
        << "camera " << k << "\nsample\n"
        << rotation << "\nstated\n"
        << stated.rotation;
  }
  // The held first camera gets its share of the rig's uncertainty, not none.
  EXPECT_GT(LargestAxisSd(shape.Camera(0).centre), 1e-5);
}

// Ceres' quaternion tangent and translation increments, applied by ceres::EigenQuaternionManifold::Plus
// and by adding to t, move (w, dC) by the stated Jacobian: central differences agree to their O(h^2).
TEST(RigShapeCovariance, TheCeresTangentJacobianMatchesFiniteDifferences) {
  const Rigid3d pose = testing::CamFromWorldLookingAt({4.2, 2.6, -2.1}, {0.1, 0.9, 0.3});
  const Eigen::Matrix<double, 6, 6> jacobian = RotationAndCentreFromCeresTangent(pose);
  const ceres::EigenQuaternionManifold manifold;
  auto state = [&](const Eigen::Matrix<double, 6, 1>& delta) {
    Rigid3d moved = pose;
    manifold.Plus(pose.rotation.coeffs().data(), delta.data(), moved.rotation.coeffs().data());
    moved.translation += delta.tail<3>();
    Eigen::Matrix<double, 6, 1> x;
    x.head<3>() =
        RotationVectorFromQuaternion(Eigen::Quaterniond(moved.rotation * pose.rotation.conjugate()));
    x.tail<3>() = Centre(moved) - Centre(pose);
    return x;
  };
  constexpr double kStep = 1e-6;
  for (int c = 0; c < 6; ++c) {
    Eigen::Matrix<double, 6, 1> delta = Eigen::Matrix<double, 6, 1>::Zero();
    delta(c) = kStep;
    const Eigen::Matrix<double, 6, 1> numeric = (state(delta) - state(-delta)) / (2 * kStep);
    // The centre is ~5 m out: rounding of 1e-16 * 5 m over 2e-6 is 3e-10; h^2 terms are smaller.
    EXPECT_LT((numeric - jacobian.col(c)).norm(), 1e-8) << "column " << c << "\n"
                                                        << numeric.transpose() << "\n"
                                                        << jacobian.col(c).transpose();
  }
}

TEST(RigShapeCovariance, BestRigidAlignmentRecoversAKnownMotion) {
  const std::vector<Rigid3d> poses = Ring(7);
  const Rigid3d to_from_from(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized())),
      Eigen::Vector3d(0.3, -1.2, 2.0));
  std::vector<Eigen::Vector3d> from, to;
  for (const Rigid3d& p : poses) {
    from.push_back(Centre(p));
    to.push_back(to_from_from * from.back());
  }
  const Rigid3d found = BestRigidAlignment(from, to);
  EXPECT_LT(found.rotation.angularDistance(to_from_from.rotation), 1e-12);
  EXPECT_LT((found.translation - to_from_from.translation).norm(), 1e-12);
  EXPECT_THROW(BestRigidAlignment(from, {}), std::invalid_argument);
}

TEST(RigShapeCovariance, TwoCamerasKeepTheRotationAboutTheirBaseline) {
  const std::vector<Rigid3d> poses = {testing::CamFromWorldLookingAt({-1, 1, 4}, {0, 1, 0}),
                                      testing::CamFromWorldLookingAt({1, 1, 4}, {0, 1, 0})};
  // Only a rotation of the world about the baseline (the x axis through the centres at y = 1, z = 4): the
  // centres do not move, so it stays in the orientations.
  Eigen::VectorXd motion(12);
  for (int k = 0; k < 2; ++k) {
    motion.segment<3>(6 * k) = -(poses[k].RotationMatrix() * Eigen::Vector3d::UnitX());
    motion.segment<3>(6 * k + 3).setZero();
  }
  const Eigen::MatrixXd covariance = 1e-6 * motion * motion.transpose();
  const RigShapeCovariance shape = RigShapeCovarianceOf(poses, covariance);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(LargestAxisSd(shape.Camera(k).centre), 1e-12);
    EXPECT_NEAR(LargestAxisSd(shape.Camera(k).rotation), 1e-3, 1e-12);
  }
  // Along the baseline, a shift of both centres is a translation and goes; a change of their distance is
  // the rig's shape and stays, half on each camera.
  for (const double sign : {1.0, -1.0}) {
    Eigen::VectorXd along = Eigen::VectorXd::Zero(12);
    along.segment<3>(3) = Eigen::Vector3d(1e-3, 0, 0);
    along.segment<3>(9) = Eigen::Vector3d(sign * 1e-3, 0, 0);
    const RigShapeCovariance moved = RigShapeCovarianceOf(poses, along * along.transpose());
    for (int k = 0; k < 2; ++k)
      EXPECT_NEAR(LargestAxisSd(moved.Camera(k).centre), sign > 0 ? 0 : 1e-3, 1e-12) << "sign " << sign;
  }
}

// Independent isotropic centre errors of SD sigma: |dC_k| / sigma follows the chi distribution with 3
// degrees of freedom, so the largest of n is below r with probability F(r)^n, F(r) = erf(r / sqrt 2) -
// sqrt(2 / pi) r exp(-r^2 / 2).
TEST(RigShapeCovariance, LargestCentreErrorQuantilesFollowTheChiDistribution) {
  constexpr int kCameras = 12;
  constexpr double kSigmaM = 4e-4;
  RigShapeCovariance shape{Eigen::MatrixXd::Zero(6 * kCameras, 6 * kCameras)};
  for (int k = 0; k < kCameras; ++k)
    shape.joint.block<3, 3>(6 * k + 3, 6 * k + 3) = kSigmaM * kSigmaM * Eigen::Matrix3d::Identity();
  auto probability_below = [](double r) {
    const double chi3 = std::erf(r / std::sqrt(2.0)) - std::sqrt(2 / M_PI) * r * std::exp(-r * r / 2);
    return std::pow(chi3, kCameras);
  };
  for (const double q : {0.5, 0.95}) {
    const double r = shape.LargestCentreErrorQuantiles({q}, 20000)[0] / kSigmaM;
    // 20000 draws: the empirical quantile's probability is within 4 SD of q, sqrt(q (1 - q) / 20000).
    EXPECT_NEAR(probability_below(r), q, 4 * std::sqrt(q * (1 - q) / 20000)) << "quantile " << q;
  }
  // Every camera with the same error: the largest is that one error, a single chi-3 of SD sigma.
  RigShapeCovariance together{Eigen::MatrixXd::Zero(6 * kCameras, 6 * kCameras)};
  for (int k = 0; k < kCameras; ++k)
    for (int l = 0; l < kCameras; ++l)
      together.joint.block<3, 3>(6 * k + 3, 6 * l + 3) = kSigmaM * kSigmaM * Eigen::Matrix3d::Identity();
  const double r = together.LargestCentreErrorQuantiles({0.5}, 20000)[0] / kSigmaM;
  const double chi3 = std::erf(r / std::sqrt(2.0)) - std::sqrt(2 / M_PI) * r * std::exp(-r * r / 2);
  EXPECT_NEAR(chi3, 0.5, 4 * std::sqrt(0.25 / 20000));
  // The same draws every time.
  EXPECT_EQ(shape.LargestCentreErrorQuantiles({0.5}), shape.LargestCentreErrorQuantiles({0.5}));
  EXPECT_THROW(shape.LargestCentreErrorQuantiles({1.0}), std::invalid_argument);
}

TEST(RigShapeCovariance, RefusesACovarianceOfTheWrongSize) {
  EXPECT_THROW(RigShapeCovarianceOf(Ring(3), Eigen::MatrixXd::Identity(12, 12)), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
