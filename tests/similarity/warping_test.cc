#include "similarity/warping.h"

#include <gtest/gtest.h>

#include "tests/similarity/synthetic_motion.h"

namespace mocap {
namespace {

TEST(Warping, WarpFunctionAveragesHorizontalRuns) {
  const DtwPath path = {{0, 0}, {0, 1}, {0, 2}, {1, 3}, {2, 3}, {3, 4}};
  EXPECT_EQ(WarpFunction(path, 4), (std::vector<double>{1, 3, 3, 4}));
  EXPECT_EQ(InverseWarpFunction(path, 5), (std::vector<double>{0, 0, 0, 1.5, 3}));
  EXPECT_THROW(WarpFunction(path, 5), std::invalid_argument);  // Row 4 is missing.
}

TEST(Warping, ResampleAtIntegerFramesIsIdentityAndHalfwayIsSlerp) {
  const KinematicModel model = testing::SmallBody();
  const Motion m = testing::SmoothRandomMotion(model, 12, 4);
  const std::vector<double> frames = {0, 3, 11, 2.5};
  const Motion r = ResampleMotion(m, frames, 30);
  EXPECT_EQ(r.NumFrames(), 4);
  EXPECT_EQ(r.FrameRateHz(), 30);
  constexpr double kTolerance = 1e-12;
  for (int j = 0; j < m.NumJoints(); ++j) {
    EXPECT_NEAR(r.LocalRotation(1, j).angularDistance(m.LocalRotation(3, j)), 0, 1e-7);
    const Eigen::Quaterniond mid = m.LocalRotation(2, j).slerp(0.5, m.LocalRotation(3, j));
    EXPECT_NEAR(r.LocalRotation(3, j).angularDistance(mid), 0, 1e-7);
  }
  EXPECT_NEAR((r.RootPositionInWorld(3) - 0.5 * (m.RootPositionInWorld(2) + m.RootPositionInWorld(3))).norm(),
              0, kTolerance);
  EXPECT_NEAR((r.RootPositionInWorld(2) - m.RootPositionInWorld(11)).norm(), 0, kTolerance);
}

TEST(Warping, WarpMotionPutsBOnATimeline) {
  const KinematicModel model = testing::SmallBody();
  const Motion b = testing::SmoothRandomMotion(model, 6, 4);
  const DtwPath path = {{0, 0}, {1, 0}, {2, 1}, {2, 2}, {3, 3}, {4, 4}, {4, 5}};
  const Motion w = WarpMotion(b, path, 5, 120);
  ASSERT_EQ(w.NumFrames(), 5);
  EXPECT_NEAR(
      (w.RootPositionInWorld(2) - b.RootPositionInWorld(1) * 0.5 - b.RootPositionInWorld(2) * 0.5).norm(), 0,
      1e-12);
  EXPECT_NEAR((w.RootPositionInWorld(1) - b.RootPositionInWorld(0)).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace mocap
