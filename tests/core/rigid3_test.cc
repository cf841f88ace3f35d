#include "core/rigid3.h"

#include <ceres/rotation.h>
#include <gtest/gtest.h>

namespace mocap {
namespace {

constexpr double kTol = 1e-12;

Rigid3d RandomRigid(int seed) {
  std::srand(seed);
  Eigen::Quaterniond q(Eigen::Vector4d::Random());
  q.normalize();
  return Rigid3d(q, Eigen::Vector3d::Random());
}

TEST(Rigid3, ComposesRightToLeft) {
  const Rigid3d c_from_b = RandomRigid(1), b_from_a = RandomRigid(2);
  const Eigen::Vector3d x_in_a(0.3, -1.2, 2.0);
  EXPECT_LT(((c_from_b * b_from_a) * x_in_a - c_from_b * (b_from_a * x_in_a)).norm(), kTol);
}

TEST(Rigid3, InverseUndoesTransform) {
  const Rigid3d b_from_a = RandomRigid(3);
  const Eigen::Vector3d x_in_a(1, 2, 3);
  EXPECT_LT((b_from_a.Inverse() * (b_from_a * x_in_a) - x_in_a).norm(), kTol);
  const Rigid3d identity = b_from_a * b_from_a.Inverse();
  EXPECT_LT(identity.translation.norm(), kTol);
  EXPECT_NEAR(std::abs(identity.rotation.w()), 1.0, kTol);
}

TEST(Rigid3, MatrixFormMatchesPointForm) {
  const Rigid3d t = RandomRigid(4);
  const Eigen::Vector3d x(0.5, 0.25, -4);
  EXPECT_LT((t.Matrix3x4() * x.homogeneous() - t * x).norm(), kTol);
}

TEST(Rigid3, AxisAngleFollowsRightHandRule) {
  const Eigen::Quaterniond q = QuaternionFromAxisAngle<double>(Eigen::Vector3d::UnitY(), M_PI / 2);
  // Rotating +x by +90 degrees about +y gives -z.
  EXPECT_LT((q * Eigen::Vector3d::UnitX() - Eigen::Vector3d(0, 0, -1)).norm(), kTol);
}

// Pins the storage orders: Eigen's coeffs() are x,y,z,w; ceres/rotation.h and files use w,x,y,z.
TEST(Rigid3, QuaternionOrderEigenVersusCeres) {
  const Eigen::Quaterniond q = QuaternionFromAxisAngle<double>(Eigen::Vector3d(1, 2, 3).normalized(), 0.7);
  EXPECT_EQ(q.coeffs()[3], q.w());
  const Eigen::Vector4d wxyz = ToWxyz(q);
  const Eigen::Vector3d p(0.1, -0.4, 2.5);
  Eigen::Vector3d rotated_by_ceres;
  ceres::QuaternionRotatePoint(wxyz.data(), p.data(), rotated_by_ceres.data());
  EXPECT_LT((rotated_by_ceres - q * p).norm(), kTol);
  // Passing Eigen's raw storage to Ceres would be wrong: it reads x as w.
  Eigen::Vector3d wrong;
  ceres::QuaternionRotatePoint(q.coeffs().data(), p.data(), wrong.data());
  EXPECT_GT((wrong - q * p).norm(), 1e-3);
  EXPECT_TRUE(FromWxyz(wxyz).isApprox(q, kTol));
}

}  // namespace
}  // namespace mocap
