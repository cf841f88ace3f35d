#include "calib/rig_shape_covariance.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/QR>

#include "core/rotation_vector.h"

namespace mocap {

CameraPoseCovariance RigShapeCovariance::Camera(int k) const {
  return {joint.block<3, 3>(6 * k, 6 * k), joint.block<3, 3>(6 * k + 3, 6 * k + 3)};
}

std::vector<double> RigShapeCovariance::LargestCentreErrorQuantiles(const std::vector<double>& quantiles,
                                                                    int draws) const {
  for (const double q : quantiles)
    if (!(q > 0 && q < 1) || draws < 1)
      throw std::invalid_argument("largest centre error: quantile " + std::to_string(q) + " of " +
                                  std::to_string(draws) + " draws");
  const int n = NumCameras();
  // A square root of the centres' covariance (singular when cameras were held): V sqrt(D).
  Eigen::MatrixXd centres(3 * n, 3 * n);
  for (int k = 0; k < n; ++k)
    for (int l = 0; l < n; ++l) centres.block<3, 3>(3 * k, 3 * l) = joint.block<3, 3>(6 * k + 3, 6 * l + 3);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(0.5 * (centres + centres.transpose()));
  const Eigen::MatrixXd factor =
      eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0).cwiseSqrt().asDiagonal();
  std::mt19937_64 random(20261222);
  std::normal_distribution<double> normal;
  std::vector<double> largest(draws);
  Eigen::VectorXd z(3 * n);
  for (double& value : largest) {
    for (int i = 0; i < 3 * n; ++i) z(i) = normal(random);
    const Eigen::VectorXd error = factor * z;
    value = 0;
    for (int k = 0; k < n; ++k) value = std::max(value, error.segment<3>(3 * k).norm());
  }
  std::vector<double> out;
  for (const double q : quantiles) {
    const auto at =
        largest.begin() + std::min<std::ptrdiff_t>(draws - 1, static_cast<std::ptrdiff_t>(q * draws));
    std::nth_element(largest.begin(), at, largest.end());
    out.push_back(*at);
  }
  return out;
}

RigShapeCovariance RigShapeCovarianceOf(const std::vector<Rigid3d>& cam_from_world,
                                        const Eigen::MatrixXd& pose_covariance) {
  const int n = static_cast<int>(cam_from_world.size());
  if (pose_covariance.rows() != 6 * n || pose_covariance.cols() != 6 * n)
    throw std::invalid_argument("rig shape covariance: " + std::to_string(n) + " cameras need a " +
                                std::to_string(6 * n) + "-square pose covariance, not " +
                                std::to_string(pose_covariance.rows()) + " x " +
                                std::to_string(pose_covariance.cols()));
  std::vector<Eigen::Vector3d> centres(n);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) {
    centres[k] = -(cam_from_world[k].rotation.conjugate() * cam_from_world[k].translation);
    centroid += centres[k] / n;
  }
  // gauge: the state's motion under the rigid motion (tau, omega); of_centres: its centre rows alone.
  Eigen::MatrixXd gauge = Eigen::MatrixXd::Zero(6 * n, 6), of_centres = Eigen::MatrixXd::Zero(3 * n, 6);
  for (int k = 0; k < n; ++k) {
    gauge.block<3, 3>(6 * k, 3) = -cam_from_world[k].RotationMatrix();
    gauge.block<3, 3>(6 * k + 3, 0) = Eigen::Matrix3d::Identity();
    gauge.block<3, 3>(6 * k + 3, 3) = -CrossMatrix(Eigen::Vector3d(centres[k] - centroid));
    of_centres.middleRows<3>(3 * k) = gauge.middleRows<3>(6 * k + 3);
  }
  // The least-squares rigid motion of centre errors dC is pinv(of_centres) dC; removing it from the whole
  // state is x -> x - gauge pinv(of_centres) S x, S picking the centre rows.
  const Eigen::MatrixXd fit = of_centres.completeOrthogonalDecomposition().pseudoInverse();
  Eigen::MatrixXd removal = Eigen::MatrixXd::Identity(6 * n, 6 * n);
  for (int k = 0; k < n; ++k) removal.middleCols<3>(6 * k + 3) -= gauge * fit.middleCols<3>(3 * k);
  return {removal * pose_covariance * removal.transpose()};
}

Eigen::Matrix<double, 6, 6> RotationAndCentreFromCeresTangent(const Rigid3d& cam_from_world) {
  const Eigen::Matrix3d r_t = cam_from_world.RotationMatrix().transpose();
  Eigen::Matrix<double, 6, 6> jacobian;
  jacobian << 2 * Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Zero(),
      -2 * r_t * CrossMatrix(cam_from_world.translation), -r_t;
  return jacobian;
}

Rigid3d BestRigidAlignment(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to) {
  if (from.size() != to.size() || from.empty())
    throw std::invalid_argument("rigid alignment: " + std::to_string(from.size()) + " points onto " +
                                std::to_string(to.size()));
  // Dynamic rows: Eigen::umeyama on 3 x N blocks trips a GCC 12 -Warray-bounds false positive.
  const int n = static_cast<int>(from.size());
  Eigen::MatrixXd a(3, n), b(3, n);
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < 3; ++i) {
      a(i, k) = from[k](i);
      b(i, k) = to[k](i);
    }
  const Eigen::Matrix4d m = Eigen::umeyama(a, b, false);
  return Rigid3d::FromMatrix(m.topLeftCorner<3, 3>(), m.topRightCorner<3, 1>());
}

double LargestAxisSd(const Eigen::Matrix3d& covariance) {
  const Eigen::Matrix3d symmetric = 0.5 * (covariance + covariance.transpose());
  return std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(symmetric).eigenvalues()(2)));
}

}  // namespace mocap
