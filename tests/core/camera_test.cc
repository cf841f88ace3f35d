#include "core/camera.h"

#include <iostream>
#include <random>

#include <ceres/ceres.h>
#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

namespace mocap {
namespace {

constexpr double kMaxRoundTripErrorPx = 1e-9;
constexpr double kMaxOpenCvDifferencePx = 1e-9;

// A 1920x1080 camera with strong barrel distortion. With k1 = -0.3 and k2 = 0.1 the radial map
// r -> r (1 - 0.3 r² + 0.1 r⁴) has derivative 1 - 0.9 r² + 0.5 r⁴ > 0 for all r (discriminant 0.81 - 2 < 0),
// so the distortion is invertible over the whole image, as a real lens's is over its field of view.
Camera StrongDistortionCamera() {
  Camera camera;
  camera.name = "cam01";
  camera.width_px = 1920;
  camera.height_px = 1080;
  camera.fx_px() = 1000;
  camera.fy_px() = 1002;
  camera.cx_px() = 955.5;
  camera.cy_px() = 541.25;
  camera.SetDistortion({-0.3, 0.1, 1e-3, -5e-4, -0.01});
  camera.cam_from_world =
      Rigid3d(Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized())),
              Eigen::Vector3d(0.1, -0.2, 4.0));
  return camera;
}

TEST(Camera, UndistortThenProjectRoundTripsOverWholeImage) {
  const Camera camera = StrongDistortionCamera();
  const double* intrinsics = camera.intrinsics.data();
  double max_error_px = 0;
  int num_pixels = 0;
  for (double v = -0.5; v <= camera.height_px - 0.5; v += 13.5) {
    for (double u = -0.5; u <= camera.width_px - 0.5; u += 17.25) {
      const Eigen::Vector2d pixel(u, v);
      const auto ray = camera.RayInCamFromPixel(pixel);
      ASSERT_TRUE(ray.has_value()) << "pixel " << pixel.transpose();
      const Eigen::Vector2d back =
          PixelFromCam(CameraModel::kOpenCv, intrinsics, Eigen::Vector3d(*ray * 3.7));
      max_error_px = std::max(max_error_px, (back - pixel).norm());
      ++num_pixels;
    }
  }
  EXPECT_GT(num_pixels, 8000);
  EXPECT_LT(max_error_px, kMaxRoundTripErrorPx);
  std::cout << "round trip over " << num_pixels << " pixels: max error " << max_error_px << " px\n";
}

// Why Newton: OpenCV's cv::undistortPoints with its default criterion (5 fixed-point iterations) leaves pixel
// errors far above ours near the corners of a strongly distorted image.
TEST(Camera, NewtonUndistortionBeatsOpenCvDefault) {
  const Camera camera = StrongDistortionCamera();
  const double* intrinsics = camera.intrinsics.data();
  const cv::Mat k = (cv::Mat_<double>(3, 3) << camera.fx_px(), 0, camera.cx_px(), 0, camera.fy_px(),
                     camera.cy_px(), 0, 0, 1);
  const Distortion d = camera.distortion();
  const cv::Mat dist = (cv::Mat_<double>(1, 5) << d.k1, d.k2, d.p1, d.p2, d.k3);
  std::vector<cv::Point2d> pixels;
  for (double v = -0.5; v <= camera.height_px - 0.5; v += 53.9) {
    for (double u = -0.5; u <= camera.width_px - 0.5; u += 95.9) pixels.emplace_back(u, v);
  }
  std::vector<cv::Point2d> undistorted;
  cv::undistortPoints(pixels, undistorted, k, dist);
  double ours_px = 0, opencv_px = 0;
  for (std::size_t i = 0; i < pixels.size(); ++i) {
    const Eigen::Vector2d pixel(pixels[i].x, pixels[i].y);
    const Eigen::Vector2d back_opencv = PixelFromCam(CameraModel::kOpenCv, intrinsics,
                                                     Eigen::Vector3d(undistorted[i].x, undistorted[i].y, 1));
    opencv_px = std::max(opencv_px, (back_opencv - pixel).norm());
    const auto xy = camera.UndistortPixel(pixel);
    ASSERT_TRUE(xy.has_value());
    ours_px = std::max(
        ours_px,
        (PixelFromCam(CameraModel::kOpenCv, intrinsics, Eigen::Vector3d(xy->x(), xy->y(), 1)) - pixel)
            .norm());
  }
  std::cout << "undistortion round trip over " << pixels.size() << " pixels: ours " << ours_px
            << " px, OpenCV default " << opencv_px << " px\n";
  EXPECT_LT(ours_px, kMaxRoundTripErrorPx);
  EXPECT_GT(opencv_px, 1e3 * kMaxRoundTripErrorPx);
}

TEST(Camera, ProjectThenUndistortRoundTripsWithK1Only) {
  Camera camera = StrongDistortionCamera();
  camera.SetDistortion({-0.3, 0, 0, 0, 0});
  // k1 = -0.3 alone folds over at r = 1/sqrt(0.9); keep rays inside r < 0.9 (the image corner at f = 1000 is
  // r ~ 1.1 after distortion, beyond the fold, so such a lens could not have produced it).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(-0.63, 0.63);
  double max_error_px = 0;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Vector3d point_in_cam(uniform(rng), uniform(rng), 1.0);
    const double* intrinsics = camera.intrinsics.data();
    const Eigen::Vector2d pixel = PixelFromCam(CameraModel::kOpenCv, intrinsics, point_in_cam);
    const auto xy = camera.UndistortPixel(pixel);
    ASSERT_TRUE(xy.has_value());
    const Eigen::Vector2d back =
        PixelFromCam(CameraModel::kOpenCv, intrinsics, Eigen::Vector3d(xy->x(), xy->y(), 1));
    max_error_px = std::max(max_error_px, (back - pixel).norm());
    // The undistorted point itself is recovered too (the map is one-to-one here).
    EXPECT_LT((*xy - point_in_cam.head<2>()).norm(), 1e-9);
  }
  EXPECT_LT(max_error_px, kMaxRoundTripErrorPx);
}

TEST(Camera, UndistortReportsFailureBeyondTheFold) {
  Camera camera = StrongDistortionCamera();
  camera.SetDistortion({-0.3, 0, 0, 0, 0});
  // The largest distorted radius k1 = -0.3 can produce is 2/3 / sqrt(0.9) = 0.703; ask for 1.0.
  EXPECT_FALSE(camera.UndistortPixel({camera.cx_px() + 1.0 * camera.fx_px(), camera.cy_px()}).has_value());
}

TEST(Camera, ProjectionMatchesOpenCvProjectPoints) {
  const Camera camera = StrongDistortionCamera();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> uniform(-1.5, 1.5);
  std::vector<cv::Point3d> points;
  std::vector<Eigen::Vector3d> points_eigen;
  while (points.size() < 2000) {
    const Eigen::Vector3d p(uniform(rng), uniform(rng), uniform(rng));
    if ((camera.cam_from_world * p).z() < 1.0) continue;
    points.emplace_back(p.x(), p.y(), p.z());
    points_eigen.push_back(p);
  }
  const Eigen::AngleAxisd angle_axis(camera.cam_from_world.rotation);
  const Eigen::Vector3d rvec_eigen = angle_axis.axis() * angle_axis.angle();
  const cv::Mat rvec = (cv::Mat_<double>(3, 1) << rvec_eigen.x(), rvec_eigen.y(), rvec_eigen.z());
  const Eigen::Vector3d& t = camera.cam_from_world.translation;
  const cv::Mat tvec = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
  const cv::Mat k = (cv::Mat_<double>(3, 3) << camera.fx_px(), 0, camera.cx_px(), 0, camera.fy_px(),
                     camera.cy_px(), 0, 0, 1);
  const Distortion d = camera.distortion();
  const cv::Mat dist = (cv::Mat_<double>(1, 5) << d.k1, d.k2, d.p1, d.p2, d.k3);
  std::vector<cv::Point2d> projected;
  cv::projectPoints(points, rvec, tvec, k, dist, projected);
  double max_difference_px = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto ours = camera.Project(points_eigen[i]);
    ASSERT_TRUE(ours.has_value());
    max_difference_px =
        std::max(max_difference_px, (*ours - Eigen::Vector2d(projected[i].x, projected[i].y)).norm());
  }
  EXPECT_LT(max_difference_px, kMaxOpenCvDifferencePx);
  std::cout << "against cv::projectPoints on " << points.size() << " points: max " << max_difference_px
            << " px\n";
}

TEST(Camera, PointBehindCameraHasNoProjection) {
  const Camera camera = StrongDistortionCamera();
  const Eigen::Vector3d behind = camera.cam_from_world.Inverse() * Eigen::Vector3d(0, 0, -1);
  EXPECT_FALSE(camera.Project(behind).has_value());
}

// The templated projection as a Ceres cost: residual = pixel of a world point, over intrinsics, pose and
// point.
struct ProjectionFunctor {
  template <typename T>
  bool operator()(const T* intrinsics, const T* rotation_xyzw, const T* translation, const T* point,
                  T* pixel) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q(rotation_xyzw);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(translation);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> p(point);
    Eigen::Map<Eigen::Matrix<T, 2, 1>> out(pixel);
    out = PixelFromWorld<T>(CameraModel::kOpenCv, intrinsics, q, t, p);
    return true;
  }
};

// Automatic-differentiation Jacobians of the templated projection against central differences, per parameter
// block (intrinsics 9, rotation 4 in Eigen order, translation 3, point 3). Central differences with step h
// have truncation error O(h²) and rounding error O(eps/h): with h = 1e-6 relative, both are below 1e-6
// relative.
TEST(Camera, TemplatedProjectionJacobiansMatchNumericDifferences) {
  constexpr double kMaxRelativeJacobianError = 1e-6;
  const Camera camera = StrongDistortionCamera();
  auto intrinsics = camera.intrinsics;
  Eigen::Quaterniond q = camera.cam_from_world.rotation;
  Eigen::Vector3d t = camera.cam_from_world.translation;
  Eigen::Vector3d point(0.4, -0.3, 0.2);
  ceres::AutoDiffCostFunction<ProjectionFunctor, 2, 9, 4, 3, 3> cost(new ProjectionFunctor);
  std::vector<double*> blocks = {intrinsics.data(), q.coeffs().data(), t.data(), point.data()};
  const std::vector<int> sizes = {9, 4, 3, 3};
  std::vector<std::vector<double>> jacobians;
  std::vector<double*> jacobian_ptrs;
  for (int size : sizes) jacobians.emplace_back(2 * size);
  for (auto& j : jacobians) jacobian_ptrs.push_back(j.data());
  double residual[2];
  ASSERT_TRUE(cost.Evaluate(blocks.data(), residual, jacobian_ptrs.data()));
  for (std::size_t b = 0; b < blocks.size(); ++b) {
    for (int k = 0; k < sizes[b]; ++k) {
      const double saved = blocks[b][k];
      const double h = 1e-6 * std::max(1.0, std::abs(saved));
      double plus[2], minus[2];
      blocks[b][k] = saved + h;
      cost.Evaluate(blocks.data(), plus, nullptr);
      blocks[b][k] = saved - h;
      cost.Evaluate(blocks.data(), minus, nullptr);
      blocks[b][k] = saved;
      for (int r = 0; r < 2; ++r) {
        const double numeric = (plus[r] - minus[r]) / (2 * h);
        const double analytic = jacobians[b][r * sizes[b] + k];
        EXPECT_NEAR(analytic, numeric, kMaxRelativeJacobianError * std::max(1.0, std::abs(numeric)))
            << "block " << b << " parameter " << k << " residual " << r;
      }
    }
  }
}

// Uniform samples of the region (rejection from its bounding box).
std::vector<Eigen::Vector2d> SamplesInside(const NormalizedRegion& region, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> x(region.x_min, region.x_max), y(region.y_min, region.y_max);
  std::vector<Eigen::Vector2d> samples;
  while (static_cast<int>(samples.size()) < count) {
    const Eigen::Vector2d xy(x(rng), y(rng));
    if (region.Contains(xy)) samples.push_back(xy);
  }
  return samples;
}

// Inside the region the distortion is one-to-one: undistorting the pixel of a direction gives that direction
// back. Newton stops at a residual of ~1e-15 in distorted normalised units; the inverse map amplifies it by
// at most 1 / kMinRadialSlope = 2, so 1e-12 leaves three orders of margin.
TEST(Camera, UndistortionRoundTripsInsideTheInvertibleRegion) {
  constexpr double kMaxDirectionError = 1e-12;
  Camera strong = StrongDistortionCamera();
  Camera k1_only = strong;
  k1_only.SetDistortion({-0.3, 0, 0, 0, 0});
  Camera mild = strong;  // As sim/rig_generator draws them.
  mild.SetDistortion({-0.12, 0.08, 0.001, -0.001, 0});
  for (const Camera& camera : {strong, k1_only, mild}) {
    const NormalizedRegion region = camera.InvertibleRegion();
    double max_error = 0;
    for (const Eigen::Vector2d& xy : SamplesInside(region, 4000, 5)) {
      const Eigen::Vector2d pixel =
          PixelFromCam(camera.model, camera.intrinsics.data(), Eigen::Vector3d(xy.x(), xy.y(), 1));
      const auto back = camera.UndistortPixel(pixel);
      ASSERT_TRUE(back.has_value()) << xy.transpose();
      max_error = std::max(max_error, (*back - xy).norm());
    }
    EXPECT_LT(max_error, kMaxDirectionError) << camera.distortion().k1;
  }
}

// k1 = -0.3 alone: slope 1 - 0.9 r² reaches kMinRadialSlope = 0.5 at r = sqrt(0.5 / 0.9) = 0.745, inside the
// widened field of view (corner radius ~1.3); beyond the fold (r = 1 / sqrt(0.9) = 1.054) a direction shares
// its pixel with one inside, and undistortion returns the inside one.
TEST(Camera, InvertibleRegionStopsBeforeTheFold) {
  Camera camera = StrongDistortionCamera();
  camera.SetDistortion({-0.3, 0, 0, 0, 0});
  const NormalizedRegion region = camera.InvertibleRegion();
  EXPECT_NEAR(region.max_radius, std::sqrt(0.5 / 0.9), 1e-12);
  EXPECT_NEAR(region.x_max, 1.2 * (1919.5 - 955.5) / 1000, 1e-15);
  const Eigen::Vector2d beyond(1.3, 0);
  EXPECT_FALSE(region.Contains(beyond));
  const auto back = camera.UndistortPixel(
      PixelFromCam(camera.model, camera.intrinsics.data(), Eigen::Vector3d(beyond.x(), beyond.y(), 1)));
  ASSERT_TRUE(back.has_value());
  EXPECT_GT((*back - beyond).norm(), 0.1);
}

TEST(Camera, InvertibleRegionOfAnUndistortedCameraIsTheWidenedFieldOfView) {
  Camera camera = StrongDistortionCamera();
  camera.SetDistortion({});
  const NormalizedRegion region = camera.InvertibleRegion();
  EXPECT_TRUE(std::isinf(region.max_radius));
  EXPECT_NEAR(region.x_min, 1.2 * (-0.5 - 955.5) / 1000, 1e-15);
  EXPECT_NEAR(region.y_max, 1.2 * (1079.5 - 541.25) / 1002, 1e-15);
  EXPECT_TRUE(region.Contains({region.x_max, region.y_min}));
  EXPECT_FALSE(region.Contains({region.x_max + 1e-9, 0}));
}

TEST(Camera, ModelNamesRoundTrip) {
  EXPECT_STREQ(CameraModelName(CameraModel::kOpenCv), "opencv");
  EXPECT_EQ(CameraModelFromName("opencv"), CameraModel::kOpenCv);
  EXPECT_FALSE(CameraModelFromName("fisheye").has_value());
  EXPECT_EQ(NumIntrinsics(CameraModel::kOpenCv), 9);
}

TEST(Camera, CheckRejectsNonFiniteIntrinsics) {
  Camera camera = StrongDistortionCamera();
  camera.intrinsics[4] = std::nan("");
  EXPECT_THROW(camera.Check(), std::invalid_argument);
}

TEST(Camera, CheckRejectsNonPositiveFocalLength) {
  Camera camera = StrongDistortionCamera();
  camera.fx_px() = 0;
  EXPECT_THROW(camera.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
