#include "core/triangulation.h"

#include <cmath>

#include <Eigen/SVD>

namespace mocap {

std::optional<Eigen::Vector3d> TriangulateDlt(std::span<const TriangulationView> views) {
  if (views.size() < 2) return std::nullopt;
  Eigen::MatrixXd a(2 * views.size(), 4);
  for (std::size_t i = 0; i < views.size(); ++i) {
    const Eigen::Matrix<double, 3, 4> p = views[i].cam_from_world.Matrix3x4();
    a.row(2 * i) = views[i].normalized_xy.x() * p.row(2) - p.row(0);
    a.row(2 * i + 1) = views[i].normalized_xy.y() * p.row(2) - p.row(1);
  }
  // Rows normalised so that every view weighs the same whatever its depth.
  for (int r = 0; r < a.rows(); ++r) {
    const double n = a.row(r).norm();
    if (n > 0) a.row(r) /= n;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::Vector4d x = svd.matrixV().col(3);
  if (!(std::abs(x[3]) > 1e-12 * x.head<3>().norm())) return std::nullopt;
  const Eigen::Vector3d point = x.head<3>() / x[3];
  if (!point.allFinite()) return std::nullopt;
  for (const TriangulationView& v : views) {
    if ((v.cam_from_world * point).z() <= 0) return std::nullopt;
  }
  return point;
}

double RayAngleRad(const Rigid3d& cam_a_from_world, const Rigid3d& cam_b_from_world,
                   const Eigen::Vector3d& point_in_world) {
  const Eigen::Vector3d a = point_in_world - cam_a_from_world.Inverse().translation;
  const Eigen::Vector3d b = point_in_world - cam_b_from_world.Inverse().translation;
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace mocap
