#include "core/triangulation.h"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace mocap {

std::optional<TriangulationView> TriangulationViewOf(const Camera& camera, const Eigen::Vector2d& pixel_px) {
  const auto xy = camera.UndistortPixel(pixel_px);
  if (!xy) return std::nullopt;
  return TriangulationView{camera.cam_from_world, *xy, {camera.fx_px(), camera.fy_px()}};
}

namespace {

// The null vector of the 2N x 4 DLT system as a point, checked to be finite and in front of every view.
std::optional<Eigen::Vector3d> SolveDlt(const Eigen::MatrixXd& a, std::span<const TriangulationView> views) {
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

}  // namespace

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
  return SolveDlt(a, views);
}

std::optional<Eigen::Vector3d> TriangulateWeightedDlt(std::span<const TriangulationView> views) {
  if (views.size() < 2) return std::nullopt;
  Eigen::MatrixXd a(2 * views.size(), 4);
  for (std::size_t i = 0; i < views.size(); ++i) {
    const TriangulationView& v = views[i];
    const Eigen::Matrix<double, 3, 4> p = v.cam_from_world.Matrix3x4();
    a.row(2 * i) = v.weight * v.pixels_per_unit.x() * (v.normalized_xy.x() * p.row(2) - p.row(0));
    a.row(2 * i + 1) = v.weight * v.pixels_per_unit.y() * (v.normalized_xy.y() * p.row(2) - p.row(1));
  }
  return SolveDlt(a, views);
}

namespace {

// Sum of squared weighted residuals at a point; +infinity when the point is not in front of every camera.
double Cost(std::span<const TriangulationView> views, const Eigen::Vector3d& point) {
  double sum = 0;
  for (const TriangulationView& v : views) {
    const Eigen::Vector3d p = v.cam_from_world * point;
    if (!(p.z() > 0)) return std::numeric_limits<double>::infinity();
    sum += (v.pixels_per_unit.cwiseProduct(p.head<2>() / p.z() - v.normalized_xy)).squaredNorm();
  }
  return sum;
}

}  // namespace

std::optional<Eigen::Vector3d> RefineTriangulation(std::span<const TriangulationView> views,
                                                   const Eigen::Vector3d& initial_point_in_world,
                                                   const TriangulationRefinementOptions& options) {
  if (views.size() < 2) return std::nullopt;
  Eigen::Vector3d point = initial_point_in_world;
  double cost = Cost(views, point);
  if (!std::isfinite(cost)) return std::nullopt;
  double damping = 1e-6;  // Levenberg's, relative to the normal matrix's diagonal.
  for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
    for (const TriangulationView& v : views) {
      const Eigen::Vector3d p = v.cam_from_world * point;
      const Eigen::Matrix3d r = v.cam_from_world.rotation.toRotationMatrix();
      // d(x / z, y / z) / dp, then by the chain rule through p = R X + t.
      Eigen::Matrix<double, 2, 3> d_projection;
      d_projection << 1 / p.z(), 0, -p.x() / (p.z() * p.z()), 0, 1 / p.z(), -p.y() / (p.z() * p.z());
      const Eigen::Matrix<double, 2, 3> jacobian = v.pixels_per_unit.asDiagonal() * d_projection * r;
      const Eigen::Vector2d residual = v.pixels_per_unit.cwiseProduct(p.head<2>() / p.z() - v.normalized_xy);
      normal += jacobian.transpose() * jacobian;
      gradient += jacobian.transpose() * residual;
    }
    bool accepted = false;
    for (int attempt = 0; attempt < 20 && !accepted; ++attempt) {
      Eigen::Matrix3d damped = normal;
      damped.diagonal() *= 1 + damping;
      const Eigen::Vector3d step = -damped.ldlt().solve(gradient);
      const double new_cost = step.allFinite() ? Cost(views, point + step) : cost;
      if (new_cost < cost) {
        point += step;
        cost = new_cost;
        damping = std::max(damping / 10, 1e-9);
        accepted = true;
        if (step.norm() < options.step_tolerance_m) return point;
      } else {
        damping *= 10;
      }
    }
    if (!accepted) break;  // No step lowers the cost: a minimum to working precision.
  }
  return point;
}

std::optional<Eigen::Vector3d> Triangulate(std::span<const TriangulationView> views,
                                           const TriangulationRefinementOptions& options) {
  const auto initial = TriangulateDlt(views);
  if (!initial) return std::nullopt;
  return RefineTriangulation(views, *initial, options);
}

double RayAngleRad(const Rigid3d& cam_a_from_world, const Rigid3d& cam_b_from_world,
                   const Eigen::Vector3d& point_in_world) {
  const Eigen::Vector3d a = point_in_world - cam_a_from_world.Inverse().translation;
  const Eigen::Vector3d b = point_in_world - cam_b_from_world.Inverse().translation;
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace mocap
