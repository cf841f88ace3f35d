// calib/rig_shape_covariance.h — the uncertainty of a calibrated rig's shape: where each camera stands and
// how it is turned relative to the other cameras, with the six rigid degrees of freedom taken out that no
// calibration of the cameras alone can know (where the whole rig stands in the world: the world frame sets
// them, from an L-frame or a target on the floor).
//
// A bundle adjustment states its covariance in the gauge it fixed, usually the first camera's pose: that
// camera then has no uncertainty and the others inherit its orientation's, turned into millimetres by their
// distance from it, so the figures depend on which camera came first. The rig's shape does not: it is the
// covariance of the poses once the rigid motion that best aligns the centres with their means (least
// squares over the centres) is removed. That is also what a comparison with any reference rig measures after
// the best rigid alignment of the centres (Horn's or Umeyama's, without scale): the errors left are drawn
// from this covariance, to first order.
//
// Poses are perturbed as in the calibrations: the orientation by a rotation vector w on the camera's side,
// R' = Exp(w) R for cam_from_world = (R, t), the centre C = -R^T t by dC (world frame, metres). A rigid
// motion of the world, X -> X + omega x (X - c) + tau about the centres' centroid c, moves them by
// dC = tau + omega x (C - c) and w = -R omega.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/rigid3.h"

namespace mocap {

struct CameraPoseCovariance {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Zero();  // rad^2, of w.
  Eigen::Matrix3d centre = Eigen::Matrix3d::Zero();    // m^2, of dC.
};

struct RigShapeCovariance {
  Eigen::MatrixXd joint;  // 6n x 6n: (w_0, dC_0, w_1, dC_1, ...) with the rigid motion removed.

  int NumCameras() const { return static_cast<int>(joint.rows() / 6); }
  CameraPoseCovariance Camera(int k) const;
  // Quantiles (each in (0, 1)) of the largest centre error over the cameras, |dC_k| maximised over k (metres,
  // in the covariance's units), from one set of `draws` samples of the joint Gaussian (a fixed seed: the
  // same figures every run; with 4000 draws the median is good to about 2%). One value per quantile.
  std::vector<double> LargestCentreErrorQuantiles(const std::vector<double>& quantiles,
                                                  int draws = 4000) const;
};

// pose_covariance: 6n x 6n, the joint covariance of (w_0, dC_0, w_1, dC_1, ...) of the n cameras with the
// poses cam_from_world, in any gauge (a camera whose pose was held has zero rows and columns). Returns it
// with the rigid motion removed. With fewer than three cameras, or all of them on one line, the centres
// leave the rotation about that line undetermined: it is not removed (the pseudo-inverse's choice), so the
// orientations keep the gauge's uncertainty about it. Throws std::invalid_argument when the sizes disagree.
RigShapeCovariance RigShapeCovarianceOf(const std::vector<Rigid3d>& cam_from_world,
                                        const Eigen::MatrixXd& pose_covariance);

// The Jacobian of (w, dC) with respect to the increments of a pose in Ceres' parameterisation, for
// cam_from_world = (R, t): the tangent d of ceres::EigenQuaternionManifold (an increment on the left by the
// half-angle, q' = [cos |d|, sin |d| d / |d|] q, so w = 2 d) and the translation's dt. C = -R^T t moves by
// dC = -R^T [t]x w - R^T dt. Columns (d, dt), rows (w, dC).
Eigen::Matrix<double, 6, 6> RotationAndCentreFromCeresTangent(const Rigid3d& cam_from_world);

// The rigid motion (no scale) that best aligns the points `from` with the points `to`, least squares
// (Umeyama): to_from_from. With a rig's camera centres and a reference rig's, the errors it leaves are what
// RigShapeCovariance describes. Throws std::invalid_argument when the counts differ or are zero.
Rigid3d BestRigidAlignment(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to);

// The largest standard deviation along any axis: the square root of a covariance's largest eigenvalue.
double LargestAxisSd(const Eigen::Matrix3d& covariance);

}  // namespace mocap
