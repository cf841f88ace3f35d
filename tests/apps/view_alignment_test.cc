#include "apps/view_alignment.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "similarity/joint_weights.h"
#include "similarity/pose_features.h"

namespace mocap::apps {
namespace {

constexpr int kJoints = 6, kFrames = 30;

// A moving cloud of kJoints points within 2 m of the origin.
std::vector<float> MovingCloud() {
  std::vector<float> joints;
  for (int f = 0; f < kFrames; ++f)
    for (int j = 0; j < kJoints; ++j) {
      joints.push_back(static_cast<float>(0.3 * j - 0.5 + 0.02 * f));
      joints.push_back(static_cast<float>(0.2 * j + 0.1 * std::sin(0.3 * f + j)));
      joints.push_back(static_cast<float>(0.1 * j * j - 0.4 + 0.05 * std::cos(0.2 * f * j)));
    }
  return joints;
}

// b such that a = T b: b = R_y(-theta) (a - (x0, 0, z0)).
std::vector<float> Untransformed(const std::vector<float>& a, double theta, double x0, double z0) {
  std::vector<float> b(a.size());
  for (std::size_t i = 0; i < a.size(); i += 3) {
    const double x = a[i] - x0, z = a[i + 2] - z0;
    b[i] = static_cast<float>(std::cos(theta) * x - std::sin(theta) * z);
    b[i + 1] = a[i + 1];
    b[i + 2] = static_cast<float>(std::sin(theta) * x + std::cos(theta) * z);
  }
  return b;
}

TEST(ViewAlignment, RecoversTheRotationAndTranslationOfACopy) {
  const std::vector<float> a = MovingCloud();
  const double theta = 0.7, x0 = 1.5, z0 = -0.8;
  const std::vector<float> b = Untransformed(a, theta, x0, z0);
  // Coordinates within 3 m stored as floats are rounded by 2e-7 m at most; over points ~1 m apart that moves
  // the fitted angle and offsets by about as much: 1e-5 leaves a margin of 50.
  constexpr double kRecoveryTolerance = 1e-5;
  const std::vector<PlanarAlignment> fits = AlignAlongPath(a, b, kJoints, {{0, 0}, {12, 12}, {29, 29}}, 5);
  ASSERT_EQ(fits.size(), 3u);
  for (const PlanarAlignment& fit : fits) {
    EXPECT_NEAR(fit.theta_rad, theta, kRecoveryTolerance);
    EXPECT_NEAR(fit.x0_m, x0, kRecoveryTolerance);
    EXPECT_NEAR(fit.z0_m, z0, kRecoveryTolerance);
    EXPECT_NEAR(fit.sum_of_squares, 0, kRecoveryTolerance);
  }
}

TEST(ViewAlignment, ItsResidualIsTheLibrarysPointCloudDistance) {
  const std::vector<float> a = MovingCloud();
  const std::vector<float> b = Untransformed(MovingCloud(), 0.3, 0.2, 0.1);
  std::vector<float> shifted(b.begin() + kJoints * 3 * 4, b.end());  // B starts 4 frames later: a real cost.
  auto features = [](const std::vector<float>& joints) {
    PoseFeatures f;
    const int n = static_cast<int>(joints.size() / (kJoints * 3));
    f.x_m.resize(n, kJoints), f.y_m.resize(n, kJoints), f.z_m.resize(n, kJoints);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < kJoints; ++j) {
        f.x_m(i, j) = joints[(i * kJoints + j) * 3];
        f.y_m(i, j) = joints[(i * kJoints + j) * 3 + 1];
        f.z_m(i, j) = joints[(i * kJoints + j) * 3 + 2];
      }
    for (int j = 0; j < kJoints; ++j) f.joint_names.push_back("j" + std::to_string(j));
    return f;
  };
  const PoseFeatures fa = features(a), fb = features(shifted);
  PointCloudDistanceOptions options;
  options.window_radius = 3;
  // Cells at both ends, where the windows repeat the edge frames, none where B matches A (a = b + 4).
  const std::vector<std::pair<int, int>> path = {{0, 0}, {1, 0}, {10, 2}, {29, 15}};
  const std::vector<PlanarAlignment> fits = AlignAlongPath(a, shifted, kJoints, path, options.window_radius);
  // The same closed form over the same points: equal but for the summation order.
  constexpr double kSameSumTolerance = 1e-12;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const double d =
        PointCloudDistance(fa, path[i].first, fb, path[i].second, UniformJointWeights(kJoints), options);
    EXPECT_GT(d, 1e-4) << "cell " << i;
    EXPECT_NEAR(fits[i].sum_of_squares, d, kSameSumTolerance * (1 + d)) << "cell " << i;
  }
}

TEST(ViewAlignment, RefusesCellsOutsideTheFramesAndArraysThatDoNotFit) {
  const std::vector<float> a = MovingCloud();
  EXPECT_THROW(AlignAlongPath(a, a, kJoints, {{0, kFrames}}), std::invalid_argument);
  EXPECT_THROW(AlignAlongPath(a, std::vector<float>(a.begin() + 1, a.end()), kJoints, {{0, 0}}),
               std::invalid_argument);
}

}  // namespace
}  // namespace mocap::apps
