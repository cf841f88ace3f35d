// core/camera.h — the camera models and the camera: intrinsics, image size and pose.
//
// Frames: the camera frame has x right, y down, z forward (optical axis). Pixels: raw (distorted) image
// coordinates with pixel centres on integers, the top-left pixel's centre at (0, 0), as OpenCV.
//
// Models. A camera's intrinsics are one canonical parameter array, `Camera::intrinsics`, laid out per model;
// solvers point a Ceres parameter block of kMaxNumIntrinsics doubles at `intrinsics.data()` (no copy in and
// out per evaluation) and hold the entries past NumIntrinsics(model) constant (they are zero). Every model
// starts with fx, fy, cx, cy (pixels); the distortion parameters follow. Adding a model (OpenCV's fisheye,
// Kannala-Brandt k1..k4, is the next one) means a new CameraModel, its name, its parameter count, a case in
// DistortNormalized, UndistortPixel and InvertibleRegion; solvers that go through PixelFromCam do not
// change.
//
// kOpenCv ("opencv" in rig.json): pinhole with Brown-Conrady distortion, layout fx, fy, cx, cy, k1, k2, p1,
// p2, k3. Projection of a point p_in_cam = (X, Y, Z), Z > 0:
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
#include <string_view>

#include <Eigen/Core>

#include "core/rigid3.h"

namespace mocap {

enum class CameraModel { kOpenCv };

// The largest parameter count of any model: the size of Camera::intrinsics and of a solver's block.
inline constexpr int kMaxNumIntrinsics = 9;

// Parameters the model uses (a prefix of Camera::intrinsics).
constexpr int NumIntrinsics(CameraModel model) {
  switch (model) {
    case CameraModel::kOpenCv:
      return 9;
  }
  return 0;
}
const char* CameraModelName(CameraModel model);  // As in rig.json: "opencv".
// The model of a rig.json name; std::nullopt for a name no model has.
std::optional<CameraModel> CameraModelFromName(std::string_view name);

// The OpenCV model's distortion coefficients (intrinsics 4..8).
struct Distortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  bool IsZero() const { return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0; }
};

// The OpenCV model's distortion of the normalised point (x, y), from the layout above (entries 4..8).
template <typename T>
Eigen::Matrix<T, 2, 1> DistortNormalizedOpenCv(const T* intrinsics, const Eigen::Matrix<T, 2, 1>& xy) {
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

// Applies the model's distortion to the normalised point (x, y) = (X/Z, Y/Z).
template <typename T>
Eigen::Matrix<T, 2, 1> DistortNormalized(CameraModel model, const T* intrinsics,
                                         const Eigen::Matrix<T, 2, 1>& xy) {
  switch (model) {
    case CameraModel::kOpenCv:
      break;
  }
  return DistortNormalizedOpenCv(intrinsics, xy);
}

// Pixel of a point given in the camera frame. The caller checks point_in_cam.z() > 0.
template <typename T>
Eigen::Matrix<T, 2, 1> PixelFromCam(CameraModel model, const T* intrinsics,
                                    const Eigen::Matrix<T, 3, 1>& point_in_cam) {
  const Eigen::Matrix<T, 2, 1> xy(point_in_cam[0] / point_in_cam[2], point_in_cam[1] / point_in_cam[2]);
  const Eigen::Matrix<T, 2, 1> d = DistortNormalized(model, intrinsics, xy);
  return {intrinsics[0] * d[0] + intrinsics[2], intrinsics[1] * d[1] + intrinsics[3]};
}

// Pixel of a world point for a camera with pose cam_from_world = (q (Eigen order x,y,z,w), t).
template <typename T>
Eigen::Matrix<T, 2, 1> PixelFromWorld(CameraModel model, const T* intrinsics,
                                      const Eigen::Quaternion<T>& cam_from_world_rotation,
                                      const Eigen::Matrix<T, 3, 1>& cam_from_world_translation,
                                      const Eigen::Matrix<T, 3, 1>& point_in_world) {
  return PixelFromCam(
      model, intrinsics,
      Eigen::Matrix<T, 3, 1>(cam_from_world_rotation * point_in_world + cam_from_world_translation));
}

struct UndistortOptions {
  int max_iterations = 50;
  double tolerance =
      1e-15;  // Stop when the distorted residual |d(x) - target| (normalised units) is below this.
};

// The part of the normalised plane (x, y) = (X/Z, Y/Z) where a camera's distortion is one-to-one, so that a
// pixel there has exactly one undistorted direction and UndistortPixel finds it: the image's field of view
// widened by 20% on each side (lenses are calibrated from points inside the image; beyond it the
// polynomial is an extrapolation), cut to the disc r < max_radius inside which the radial map
// r -> r (1 + k1 r² + k2 r⁴ + k3 r⁶) keeps a slope of at least kMinRadialSlope (beyond the fold the map
// turns back and two directions share a pixel; near it the inversion amplifies errors by 1 / slope).
// Tangential terms (|p1|, |p2| ~ 1e-3 in real lenses) are left out of the fold: they move it by O(p r).
// Reconstruction and calibration use it to reject points, the simulator to decide which points a camera
// records (sim/observation_synthesis.h).
struct NormalizedRegion {
  static constexpr double kFieldOfViewMargin = 1.2;
  static constexpr double kMinRadialSlope = 0.5;
  double x_min = 0, x_max = 0, y_min = 0, y_max = 0;  // The widened field of view, normalised units.
  double max_radius = 0;  // Infinite when the radial map never folds over the widened field of view.
  bool Contains(const Eigen::Vector2d& xy) const {
    return xy.x() >= x_min && xy.x() <= x_max && xy.y() >= y_min && xy.y() <= y_max &&
           xy.squaredNorm() < max_radius * max_radius;
  }
};

struct Camera {
  std::string name;
  int width_px = 0;
  int height_px = 0;
  CameraModel model = CameraModel::kOpenCv;
  // The canonical parameters of `model` (layout in the file comment); entries past NumIntrinsics(model) are
  // 0.
  std::array<double, kMaxNumIntrinsics> intrinsics{};
  Rigid3d cam_from_world;

  double& fx_px() { return intrinsics[0]; }
  double& fy_px() { return intrinsics[1]; }
  double& cx_px() { return intrinsics[2]; }
  double& cy_px() { return intrinsics[3]; }
  double fx_px() const { return intrinsics[0]; }
  double fy_px() const { return intrinsics[1]; }
  double cx_px() const { return intrinsics[2]; }
  double cy_px() const { return intrinsics[3]; }
  // The OpenCV model's coefficients (throw std::invalid_argument for another model).
  Distortion distortion() const;
  void SetDistortion(const Distortion& distortion);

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
  // Where the distortion is one-to-one (see NormalizedRegion).
  NormalizedRegion InvertibleRegion() const;

  // Throws std::invalid_argument unless the size and focal lengths are positive, every number finite and
  // the unused intrinsics zero.
  void Check() const;
};

}  // namespace mocap
