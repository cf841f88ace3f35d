#include "similarity/point_cloud_distance.h"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "similarity/pose_features.h"
#include "tests/similarity/synthetic_motion.h"

namespace mocap {
namespace {

struct Cloud {
  std::vector<Eigen::Vector3d> a, b;
  std::vector<double> w;
};

Cloud RandomCloud(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-1, 1);
  Cloud c;
  for (int i = 0; i < n; ++i) {
    c.a.emplace_back(2 * u(rng), u(rng), 2 * u(rng));
    c.b.emplace_back(2 * u(rng) + 3, u(rng), 2 * u(rng) - 1);
    c.w.push_back(0.1 + std::abs(u(rng)));
  }
  return c;
}

// Minimum over theta of the objective with the optimal translation for that theta (the weighted centroids
// aligned), by a dense grid and golden-section refinement: an independent check of the closed form.
double SearchOverTheta(const Cloud& c) {
  auto objective = [&](double theta) {
    const double cs = std::cos(theta), sn = std::sin(theta);
    double w = 0, xa = 0, za = 0, xb = 0, zb = 0;
    for (std::size_t i = 0; i < c.a.size(); ++i) {
      w += c.w[i];
      xa += c.w[i] * c.a[i].x();
      za += c.w[i] * c.a[i].z();
      xb += c.w[i] * (cs * c.b[i].x() + sn * c.b[i].z());
      zb += c.w[i] * (-sn * c.b[i].x() + cs * c.b[i].z());
    }
    return AlignedSumOfSquares(c.a, c.b, c.w, theta, (xa - xb) / w, (za - zb) / w);
  };
  constexpr int kSteps = 3600;
  double best_theta = 0, best = objective(0);
  for (int k = 1; k < kSteps; ++k) {
    const double theta = -std::numbers::pi + 2 * std::numbers::pi * k / kSteps;
    const double value = objective(theta);
    if (value < best) {
      best = value;
      best_theta = theta;
    }
  }
  double lo = best_theta - 2 * std::numbers::pi / kSteps, hi = best_theta + 2 * std::numbers::pi / kSteps;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int it = 0; it < 200; ++it) {
    const double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    if (objective(x1) < objective(x2)) {
      hi = x2;
    } else {
      lo = x1;
    }
  }
  return std::min(best, objective((lo + hi) / 2));
}

TEST(PointCloudDistance, ClosedFormEqualsSearchOverThetaAndIsNeverWorse) {
  // The search converges to the true minimum to rounding (golden section to ~1e-16 rad); objective values are
  // O(10 m^2), so 1e-9 relative is far above the rounding of either method.
  constexpr double kRelativeTolerance = 1e-9;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Cloud c = RandomCloud(rng, 5 + trial);
    const PlanarAlignment closed = AlignPointCloudsAboutY(c.a, c.b, c.w);
    const double searched = SearchOverTheta(c);
    EXPECT_LE(closed.sum_of_squares, searched * (1 + kRelativeTolerance)) << "trial " << trial;
    EXPECT_NEAR(closed.sum_of_squares, searched, kRelativeTolerance * searched) << "trial " << trial;
    // The reported transform attains the reported minimum.
    EXPECT_NEAR(AlignedSumOfSquares(c.a, c.b, c.w, closed.theta_rad, closed.x0_m, closed.z0_m),
                closed.sum_of_squares, kRelativeTolerance * searched);
  }
}

TEST(PointCloudDistance, RecoversAnExactRigidTransform) {
  constexpr double kMaxError = 1e-12;  // Exact data: only rounding of O(1) numbers remains.
  std::mt19937 rng(11);
  Cloud c = RandomCloud(rng, 12);
  const double theta = 2.5, x0 = 1, z0 = -3;  // theta > pi/2: the case atan (instead of atan2) gets wrong.
  for (std::size_t i = 0; i < c.a.size(); ++i) {
    const Eigen::Vector3d& p = c.b[i];
    c.a[i] = Eigen::Vector3d(std::cos(theta) * p.x() + std::sin(theta) * p.z() + x0, p.y(),
                             -std::sin(theta) * p.x() + std::cos(theta) * p.z() + z0);
  }
  const PlanarAlignment found = AlignPointCloudsAboutY(c.a, c.b, c.w);
  EXPECT_NEAR(found.theta_rad, theta, kMaxError);
  EXPECT_NEAR(found.x0_m, x0, kMaxError);
  EXPECT_NEAR(found.z0_m, z0, kMaxError);
  EXPECT_NEAR(found.sum_of_squares, 0, kMaxError);
}

TEST(PointCloudDistance, WindowRepeatsEdgeFrames) {
  const KinematicModel model = testing::SmallBody();
  const PoseFeatures f = ComputePoseFeatures(model, testing::SmoothRandomMotion(model, 30, 1));
  const PoseFeatures g = ComputePoseFeatures(model, testing::SmoothRandomMotion(model, 30, 2));
  // With rho = 3 at frame 0, the window is frames {0, 0, 0, 0, 1, 2, 3}: the same as a motion that really has
  // three extra copies of frame 0 in front, at its frame 3.
  auto pad = [](const PoseFeatures& x, int copies) {
    PoseFeatures out = x;
    auto grow = [&](const Eigen::MatrixXd& m) {
      Eigen::MatrixXd r(m.rows() + copies, m.cols());
      r.topRows(copies) = m.row(0).replicate(copies, 1);
      r.bottomRows(m.rows()) = m;
      return r;
    };
    out.x_m = grow(x.x_m);
    out.y_m = grow(x.y_m);
    out.z_m = grow(x.z_m);
    out.rotations_wxyz = grow(x.rotations_wxyz);
    return out;
  };
  const PoseFeatures padded_f = pad(f, 3), padded_g = pad(g, 3);
  PointCloudDistanceOptions options;
  options.window_radius = 3;
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(f.NumJoints(), 1.0 / f.NumJoints());
  EXPECT_DOUBLE_EQ(PointCloudDistance(f, 0, g, 0, w, options),
                   PointCloudDistance(padded_f, 3, padded_g, 3, w, options));
  EXPECT_DOUBLE_EQ(PointCloudDistance(f, 1, g, 0, w, options),
                   PointCloudDistance(padded_f, 4, padded_g, 3, w, options));
}

TEST(PointCloudDistance, NormalisedVariantsDivideByWindowSizeAndTakeTheRoot) {
  PointCloudDistanceOptions options;
  options.window_radius = 2;
  EXPECT_DOUBLE_EQ(options.Normalize(10), 10);
  options.divide_by_window_size = true;
  EXPECT_DOUBLE_EQ(options.Normalize(10), 2);
  options.square_root = true;
  EXPECT_DOUBLE_EQ(options.Normalize(10), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(options.Normalize(-1e-18), 0);  // Rounding below zero is clamped.
  options.window_radius = -1;
  EXPECT_THROW(options.Check(), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
