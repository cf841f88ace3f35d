#include <cmath>

#include <gtest/gtest.h>

#include "similarity/pose_features.h"

namespace mocap {
namespace {

MarkerSample At(double x, double y, double z) {
  MarkerSample s;
  s.position_in_world = {x, y, z};
  return s;
}

// Gaps are interpolated linearly between the nearest samples and held at the ends; a marker never seen is left
// out; the report counts both.
TEST(MarkerPoseFeatures, InterpolatesGapsHoldsEndsAndLeavesOutUnseenMarkers) {
  MarkerTrajectories m({"A", "B", "never"}, 6, 100);
  m.Set(1, 0, At(1, 0, 0));  // A: frames 1 and 4 measured.
  m.Set(4, 0, At(4, 3, -3));
  for (int i = 0; i < 6; ++i) m.Set(i, 1, At(0, i, 0));  // B: complete.
  MarkerFeatureReport report;
  const PoseFeatures f = MarkerPoseFeatures(m, &report);
  ASSERT_EQ(f.NumJoints(), 2);
  EXPECT_EQ(f.joint_names[0], "A");
  EXPECT_EQ(f.frame_rate_hz, 100);
  EXPECT_EQ(report.left_out, std::vector<std::string>{"never"});
  EXPECT_EQ(report.filled_samples, 4);  // Frame 0 (held), 2 and 3 (interpolated), 5 (held).
  constexpr double kExact = 1e-15;
  EXPECT_NEAR(f.x_m(0, 0), 1, kExact);
  EXPECT_NEAR(f.x_m(2, 0), 2, kExact);
  EXPECT_NEAR(f.y_m(3, 0), 2, kExact);
  EXPECT_NEAR(f.z_m(3, 0), -2, kExact);
  EXPECT_NEAR(f.x_m(5, 0), 4, kExact);
  EXPECT_NEAR(f.y_m(5, 1), 5, kExact);
  EXPECT_FALSE(f.rotates[0]);
  EXPECT_EQ(f.rotations_wxyz(3, 0), 1);  // Identity rotations.
  EXPECT_EQ(f.rotations_wxyz(3, 1), 0);
}

TEST(MarkerPoseFeatures, RejectsTakesWithoutSamplesOrWithNonFinitePositions) {
  MarkerTrajectories empty({"A"}, 3, 100);
  EXPECT_THROW(MarkerPoseFeatures(empty), std::invalid_argument);
  MarkerTrajectories bad({"A"}, 2, 100);
  bad.Set(0, 0, At(0, NAN, 0));
  EXPECT_THROW(MarkerPoseFeatures(bad), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
