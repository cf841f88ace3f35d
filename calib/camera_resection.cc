#include "calib/camera_resection.h"

#include <cmath>

#include <Eigen/Eigenvalues>
#include <opencv2/calib3d.hpp>

#include "calib/opencv_pose.h"
#include "core/error.h"

namespace mocap {

namespace {

// RMS distance of the points from their best-fitting line: the root of the scatter matrix's two smallest
// eigenvalues over the point count.
double LineDistanceM(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) return 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::Vector3d eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues();
  return std::sqrt(std::max(0.0, eigenvalues[0] + eigenvalues[1]) / static_cast<double>(points.size()));
}

}  // namespace

void CameraResectionOptions::Check() const {
  MOCAP_CHECK(ransac_threshold > 0, "ransac_threshold must be positive");
  MOCAP_CHECK(min_inliers >= 6, "min_inliers must be >= 6");
  MOCAP_CHECK(min_line_distance_m > 0, "min_line_distance_m must be positive");
}

std::optional<CameraResection> ResectCamera(const std::vector<Eigen::Vector3d>& points_in_world_m,
                                            const std::vector<Eigen::Vector2d>& xy_normalised,
                                            const CameraResectionOptions& options) {
  options.Check();
  MOCAP_CHECK(points_in_world_m.size() == xy_normalised.size(), "one image point per 3-D point");
  const int n = static_cast<int>(points_in_world_m.size());
  if (n < options.min_inliers) return std::nullopt;
  if (LineDistanceM(points_in_world_m) < options.min_line_distance_m) return std::nullopt;
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (int i = 0; i < n; ++i) {
    object.emplace_back(points_in_world_m[i].x(), points_in_world_m[i].y(), points_in_world_m[i].z());
    image.emplace_back(xy_normalised[i].x(), xy_normalised[i].y());
  }
  const cv::Mat identity = cv::Mat::eye(3, 3, CV_64F);
  cv::Mat rvec, tvec;
  std::vector<int> ransac_inliers;
  constexpr int kRansacIterations = 200;
  constexpr double kRansacConfidence = 0.999;
  if (!cv::solvePnPRansac(object, image, identity, cv::noArray(), rvec, tvec, false, kRansacIterations,
                          static_cast<float>(options.ransac_threshold), kRansacConfidence, ransac_inliers,
                          cv::SOLVEPNP_EPNP) ||
      static_cast<int>(ransac_inliers.size()) < options.min_inliers)
    return std::nullopt;
  std::vector<cv::Point3d> inlier_object;
  std::vector<cv::Point2d> inlier_image;
  for (const int i : ransac_inliers) inlier_object.push_back(object[i]), inlier_image.push_back(image[i]);
  cv::solvePnPRefineLM(inlier_object, inlier_image, identity, cv::noArray(), rvec, tvec);
  CameraResection out;
  out.cam_from_world = RigidFromRvecTvec(rvec, tvec);
  out.inliers.assign(n, false);
  std::vector<Eigen::Vector3d> inlier_points;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = out.cam_from_world * points_in_world_m[i];
    if (!(p.z() > 0)) continue;
    if ((p.head<2>() / p.z() - xy_normalised[i]).norm() >= options.ransac_threshold) continue;
    out.inliers[i] = true;
    inlier_points.push_back(points_in_world_m[i]);
  }
  out.num_inliers = static_cast<int>(inlier_points.size());
  out.line_distance_m = LineDistanceM(inlier_points);
  if (out.num_inliers < options.min_inliers || out.line_distance_m < options.min_line_distance_m)
    return std::nullopt;
  return out;
}

}  // namespace mocap
