#include "core/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace mocap {

const char* CameraModelName(CameraModel model) {
  switch (model) {
    case CameraModel::kOpenCv:
      return "opencv";
  }
  return "?";
}

std::optional<CameraModel> CameraModelFromName(std::string_view name) {
  if (name == "opencv") return CameraModel::kOpenCv;
  return std::nullopt;
}

Distortion Camera::distortion() const {
  MOCAP_CHECK(model == CameraModel::kOpenCv, "camera '" << name << "': Brown-Conrady coefficients of a "
                                                        << CameraModelName(model) << " camera");
  return {intrinsics[4], intrinsics[5], intrinsics[6], intrinsics[7], intrinsics[8]};
}

void Camera::SetDistortion(const Distortion& d) {
  MOCAP_CHECK(model == CameraModel::kOpenCv, "camera '" << name << "': Brown-Conrady coefficients of a "
                                                        << CameraModelName(model) << " camera");
  intrinsics[4] = d.k1;
  intrinsics[5] = d.k2;
  intrinsics[6] = d.p1;
  intrinsics[7] = d.p2;
  intrinsics[8] = d.k3;
}

bool Camera::InImage(const Eigen::Vector2d& pixel) const {
  return pixel.x() >= -0.5 && pixel.y() >= -0.5 && pixel.x() < width_px - 0.5 && pixel.y() < height_px - 0.5;
}

std::optional<Eigen::Vector2d> Camera::Project(const Eigen::Vector3d& point_in_world) const {
  const Eigen::Vector3d point_in_cam = cam_from_world * point_in_world;
  if (!(point_in_cam.z() > 0)) return std::nullopt;
  return PixelFromCam(model, intrinsics.data(), point_in_cam);
}

std::optional<Eigen::Vector2d> Camera::UndistortPixel(const Eigen::Vector2d& pixel,
                                                      const UndistortOptions& options) const {
  const Eigen::Vector2d target((pixel.x() - cx_px()) / fx_px(), (pixel.y() - cy_px()) / fy_px());
  const Distortion d = distortion();
  if (d.IsZero()) return target;
  // Named copies rather than a structured binding: a lambda capturing a binding needs clang 16.
  const double k1 = d.k1, k2 = d.k2, p1 = d.p1, p2 = d.p2, k3 = d.k3;
  auto residual_and_jacobian = [&](const Eigen::Vector2d& xy, Eigen::Matrix2d* jacobian) {
    const double x = xy.x(), y = xy.y();
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double dradial_dr2 = k1 + r2 * (2 * k2 + 3 * k3 * r2);
    const Eigen::Vector2d distorted(x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x),
                                    y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y);
    if (jacobian) {
      (*jacobian)(0, 0) = radial + 2 * x * x * dradial_dr2 + 2 * p1 * y + 6 * p2 * x;
      (*jacobian)(0, 1) = 2 * x * y * dradial_dr2 + 2 * p1 * x + 2 * p2 * y;
      (*jacobian)(1, 0) = 2 * x * y * dradial_dr2 + 2 * p1 * x + 2 * p2 * y;
      (*jacobian)(1, 1) = radial + 2 * y * y * dradial_dr2 + 6 * p1 * y + 2 * p2 * x;
    }
    return Eigen::Vector2d(distorted - target);
  };
  Eigen::Vector2d xy = target;
  Eigen::Matrix2d jacobian;
  Eigen::Vector2d r = residual_and_jacobian(xy, &jacobian);
  double norm = r.norm();
  for (int iteration = 0; iteration < options.max_iterations && norm > options.tolerance; ++iteration) {
    const double det = jacobian.determinant();
    if (!(std::abs(det) > 1e-12)) return std::nullopt;
    const Eigen::Vector2d step = jacobian.inverse() * r;
    double scale = 1;
    Eigen::Vector2d candidate;
    Eigen::Vector2d candidate_r;
    for (int halving = 0; halving < 30; ++halving, scale *= 0.5) {
      candidate = xy - scale * step;
      candidate_r = residual_and_jacobian(candidate, nullptr);
      if (candidate_r.norm() < norm) break;
    }
    if (!(candidate_r.norm() < norm)) break;  // No progress: at the floating-point floor.
    xy = candidate;
    r = residual_and_jacobian(xy, &jacobian);
    norm = r.norm();
  }
  // Floating-point floor: the residual cannot go below a few ulps of the target's magnitude.
  const double floor = 64 * std::numeric_limits<double>::epsilon() * (1 + target.norm());
  if (!std::isfinite(norm) || norm > std::max(options.tolerance, floor)) return std::nullopt;
  return xy;
}

std::optional<Eigen::Vector3d> Camera::RayInCamFromPixel(const Eigen::Vector2d& pixel) const {
  const auto xy = UndistortPixel(pixel);
  if (!xy) return std::nullopt;
  return Eigen::Vector3d(xy->x(), xy->y(), 1).normalized();
}

NormalizedRegion Camera::InvertibleRegion() const {
  constexpr double kMargin = NormalizedRegion::kFieldOfViewMargin;
  NormalizedRegion region;
  region.x_min = kMargin * (-0.5 - cx_px()) / fx_px();
  region.x_max = kMargin * (width_px - 0.5 - cx_px()) / fx_px();
  region.y_min = kMargin * (-0.5 - cy_px()) / fy_px();
  region.y_max = kMargin * (height_px - 0.5 - cy_px()) / fy_px();
  region.max_radius = std::numeric_limits<double>::infinity();
  const Distortion d = distortion();
  // d(r radial(r²))/dr = 1 + 3 k1 r² + 5 k2 r⁴ + 7 k3 r⁶.
  auto slope = [&](double r) {
    const double r2 = r * r;
    return 1 + r2 * (3 * d.k1 + r2 * (5 * d.k2 + r2 * 7 * d.k3));
  };
  // Only radii the widened field of view reaches matter: scan up to its farthest corner for the first radius
  // where the slope falls below the floor, then bisect to it.
  const double reach =
      std::hypot(std::max(-region.x_min, region.x_max), std::max(-region.y_min, region.y_max));
  constexpr int kScanSteps = 1000;
  for (int i = 1; i <= kScanSteps; ++i) {
    double high = reach * i / kScanSteps;
    if (slope(high) >= NormalizedRegion::kMinRadialSlope) continue;
    double low = reach * (i - 1) / kScanSteps;
    for (int k = 0; k < 60; ++k) {
      const double mid = 0.5 * (low + high);
      (slope(mid) >= NormalizedRegion::kMinRadialSlope ? low : high) = mid;
    }
    region.max_radius = low;
    break;
  }
  return region;
}

void Camera::Check() const {
  MOCAP_CHECK(width_px > 0 && height_px > 0,
              "camera '" << name << "': image size must be positive, got " << width_px << "x" << height_px);
  MOCAP_CHECK(std::isfinite(fx_px()) && std::isfinite(fy_px()) && fx_px() > 0 && fy_px() > 0,
              "camera '" << name << "': focal lengths must be positive and finite");
  for (int i = 0; i < kMaxNumIntrinsics; ++i) {
    MOCAP_CHECK(std::isfinite(intrinsics[i]), "camera '" << name << "': non-finite intrinsic " << i);
    MOCAP_CHECK(i < NumIntrinsics(model) || intrinsics[i] == 0,
                "camera '" << name << "': intrinsic " << i << " is unused by the " << CameraModelName(model)
                           << " model and must be 0");
  }
  MOCAP_CHECK(cam_from_world.translation.allFinite() && cam_from_world.rotation.coeffs().allFinite() &&
                  std::abs(cam_from_world.rotation.norm() - 1) < 1e-9,
              "camera '" << name << "': cam_from_world must be finite with a unit rotation");
}

}  // namespace mocap
