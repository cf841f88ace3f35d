// core/camera.h — the camera model: OpenCV pinhole with Brown-Conrady distortion (k1 k2 p1 p2 k3).
//
// Frames: the camera frame has x right, y down, z forward (optical axis). Pixels: raw (distorted) image
// coordinates with pixel centres on integers, the top-left pixel's centre at (0, 0), as OpenCV.
//
// Projection of a point p_in_cam = (X, Y, Z), Z > 0:
//   x = X / Z, y = Y / Z, r² = x² + y²,
//   radial = 1 + k1 r² + k2 r⁴ + k3 r⁶,
//   x_d = x radial + 2 p1 x y + p2 (r² + 2 x²),   y_d = y radial + p1 (r² + 2 y²) + 2 p2 x y,
//   u = fx x_d + cx,   v = fy y_d + cy.
// This is cv::projectPoints with the five-coefficient model. The templated functions serve double and
// ceres::Jet.
#pragma once

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/rigid3.h"

namespace mocap {

struct Distortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  bool IsZero() const { return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0; }
};

// Parameter block layout used by solvers: fx, fy, cx, cy, k1, k2, p1, p2, k3.
inline constexpr int kNumIntrinsics = 9;

// Applies the distortion of `intrinsics` (layout above, entries 4..8) to the normalised point (x, y).
template <typename T>
Eigen::Matrix<T, 2, 1> DistortNormalized(const T* intrinsics, const Eigen::Matrix<T, 2, 1>& xy) {
  const T& k1 = intrinsics[4];
  const T& k2 = intrinsics[5];
  const T& p1 = intrinsics[6];
  const T& p2 = intrinsics[7];
  const T& k3 = intrinsics[8];
  const T x = xy[0];
  const T y = xy[1];
  const T r2 = x * x + y * y;
  const T radial = T(1) + r2 * (k1 + r2 * (k2 + r2 * k3));
  return {x * radial + T(2) * p1 * x * y + p2 * (r2 + T(2) * x * x),
          y * radial + p1 * (r2 + T(2) * y * y) + T(2) * p2 * x * y};
}

// Pixel of a point given in the camera frame. The caller checks point_in_cam.z() > 0.
template <typename T>
Eigen::Matrix<T, 2, 1> PixelFromCam(const T* intrinsics, const Eigen::Matrix<T, 3, 1>& point_in_cam) {
  const Eigen::Matrix<T, 2, 1> xy(point_in_cam[0] / point_in_cam[2], point_in_cam[1] / point_in_cam[2]);
  const Eigen::Matrix<T, 2, 1> d = DistortNormalized(intrinsics, xy);
  return {intrinsics[0] * d[0] + intrinsics[2], intrinsics[1] * d[1] + intrinsics[3]};
}

// Pixel of a world point for a camera with pose cam_from_world = (q (Eigen order x,y,z,w), t).
template <typename T>
Eigen::Matrix<T, 2, 1> PixelFromWorld(const T* intrinsics,
                                      const Eigen::Quaternion<T>& cam_from_world_rotation,
                                      const Eigen::Matrix<T, 3, 1>& cam_from_world_translation,
                                      const Eigen::Matrix<T, 3, 1>& point_in_world) {
  return PixelFromCam(intrinsics, Eigen::Matrix<T, 3, 1>(cam_from_world_rotation * point_in_world +
                                                         cam_from_world_translation));
}

struct UndistortOptions {
  int max_iterations = 50;
  double tolerance =
      1e-15;  // Stop when the distorted residual |d(x) - target| (normalised units) is below this.
};

struct Camera {
  std::string name;
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0, fy_px = 0, cx_px = 0, cy_px = 0;
  Distortion distortion;
  Rigid3d cam_from_world;

  std::array<double, kNumIntrinsics> Intrinsics() const;
  void SetIntrinsics(const std::array<double, kNumIntrinsics>& intrinsics);
  Eigen::Vector3d CentreInWorld() const { return cam_from_world.Inverse().translation; }
  bool InImage(const Eigen::Vector2d& pixel) const;  // Inside [-0.5, size - 0.5) on both axes.

  // Pixel of a world point; std::nullopt when the point is not in front of the camera (z <= 0 in the camera
  // frame). Does not check the image bounds (see InImage).
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& point_in_world) const;

  // Undistorted normalised coordinates (x, y) = (X/Z, Y/Z) of a raw pixel: solves distortion(x, y) = target
  // by Newton's method with the analytic 2x2 Jacobian, started from the distorted point and damped when a
  // step does not reduce the residual. std::nullopt when it does not converge (a pixel outside the region
  // where the distortion is invertible).
  std::optional<Eigen::Vector2d> UndistortPixel(const Eigen::Vector2d& pixel,
                                                const UndistortOptions& options = {}) const;
  // Unit ray through a raw pixel, in the camera frame (z > 0).
  std::optional<Eigen::Vector3d> RayInCamFromPixel(const Eigen::Vector2d& pixel) const;

  // Throws std::invalid_argument unless the size and focal lengths are positive and every number finite.
  void Check() const;
};

}  // namespace mocap
