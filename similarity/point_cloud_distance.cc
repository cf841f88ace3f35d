#include "similarity/point_cloud_distance.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "similarity/pose_features.h"

namespace mocap {

void PointCloudDistanceOptions::Check() const {
  MOCAP_CHECK(window_radius >= 0, "window_radius (rho) must be >= 0, got " << window_radius);
}

double PointCloudDistanceOptions::Normalize(double sum_of_squares) const {
  double v = std::max(sum_of_squares, 0.0);
  if (divide_by_window_size) v /= 2 * window_radius + 1;
  return square_root ? std::sqrt(v) : v;
}

PlanarAlignment AlignPointCloudsAboutY(std::span<const Eigen::Vector3d> a, std::span<const Eigen::Vector3d> b,
                                       std::span<const double> weights) {
  MOCAP_CHECK(a.size() == b.size() && a.size() == weights.size(),
              "point clouds of unequal sizes " << a.size() << ", " << b.size() << ", " << weights.size());
  double w_sum = 0, xa = 0, za = 0, xb = 0, zb = 0, cross_a = 0, cross_b = 0, yy = 0, self_a = 0, self_b = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double w = weights[i];
    w_sum += w;
    xa += w * a[i].x();
    za += w * a[i].z();
    xb += w * b[i].x();
    zb += w * b[i].z();
    cross_a += w * (a[i].x() * b[i].x() + a[i].z() * b[i].z());
    cross_b += w * (a[i].x() * b[i].z() - b[i].x() * a[i].z());
    yy += w * (a[i].y() - b[i].y()) * (a[i].y() - b[i].y());
    self_a += w * (a[i].x() * a[i].x() + a[i].z() * a[i].z());
    self_b += w * (b[i].x() * b[i].x() + b[i].z() * b[i].z());
  }
  MOCAP_CHECK(w_sum > 0, "point weights sum to zero");
  const double big_a = cross_a - (xa * xb + za * zb) / w_sum;
  const double big_b = cross_b - (xa * zb - xb * za) / w_sum;
  PlanarAlignment out;
  out.theta_rad = std::atan2(big_b, big_a);
  const double c = std::cos(out.theta_rad), s = std::sin(out.theta_rad);
  out.x0_m = (xa - xb * c - zb * s) / w_sum;
  out.z0_m = (za + xb * s - zb * c) / w_sum;
  out.sum_of_squares =
      std::max(0.0, yy + (self_a - (xa * xa + za * za) / w_sum) + (self_b - (xb * xb + zb * zb) / w_sum) -
                        2 * std::hypot(big_a, big_b));
  return out;
}

double AlignedSumOfSquares(std::span<const Eigen::Vector3d> a, std::span<const Eigen::Vector3d> b,
                           std::span<const double> weights, double theta_rad, double x0_m, double z0_m) {
  MOCAP_CHECK(a.size() == b.size() && a.size() == weights.size(), "point clouds of unequal sizes");
  const double c = std::cos(theta_rad), s = std::sin(theta_rad);
  double sum = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector3d tb(c * b[i].x() + s * b[i].z() + x0_m, b[i].y(),
                             -s * b[i].x() + c * b[i].z() + z0_m);
    sum += weights[i] * (a[i] - tb).squaredNorm();
  }
  return sum;
}

double PointCloudDistance(const PoseFeatures& a, int m, const PoseFeatures& b, int n,
                          const Eigen::VectorXd& joint_weights, const PointCloudDistanceOptions& options) {
  options.Check();
  MOCAP_CHECK(
      a.NumJoints() == b.NumJoints() && joint_weights.size() == a.NumJoints(),
      "joint counts differ: " << a.NumJoints() << ", " << b.NumJoints() << ", " << joint_weights.size());
  MOCAP_CHECK(m >= 0 && m < a.NumFrames() && n >= 0 && n < b.NumFrames(), "frame pair out of range");
  const int rho = options.window_radius, joints = a.NumJoints();
  std::vector<Eigen::Vector3d> pa, pb;
  std::vector<double> w;
  for (int t = -rho; t <= rho; ++t) {
    const int fa = std::clamp(m + t, 0, a.NumFrames() - 1), fb = std::clamp(n + t, 0, b.NumFrames() - 1);
    for (int j = 0; j < joints; ++j) {
      pa.emplace_back(a.x_m(fa, j), a.y_m(fa, j), a.z_m(fa, j));
      pb.emplace_back(b.x_m(fb, j), b.y_m(fb, j), b.z_m(fb, j));
      w.push_back(joint_weights[j]);
    }
  }
  return options.Normalize(AlignPointCloudsAboutY(pa, pb, w).sum_of_squares);
}

}  // namespace mocap
