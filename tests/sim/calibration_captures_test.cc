#include "sim/calibration_captures.h"

#include <gtest/gtest.h>

namespace mocap::sim {
namespace {

TEST(CalibrationCaptures, WandIsRigidAndSweepsTheVolume) {
  WandOptions options;
  options.num_frames = 600;
  const PointTrack wand = WandWave(options, 5);
  ASSERT_EQ(wand.NumFrames(), 600);
  ASSERT_EQ(wand.names.size(), 3u);
  constexpr double kTolM = 1e-12;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& f : wand.frames) {
    EXPECT_NEAR((f[1] - f[0]).norm(), 0.2, kTolM);
    EXPECT_NEAR((f[2] - f[0]).norm(), 0.5, kTolM);
    EXPECT_NEAR((f[2] - f[1]).norm(), 0.3, kTolM);
    for (const auto& p : f) {
      EXPECT_TRUE((p.array() >= options.volume_min_m.array() - kTolM).all());
      EXPECT_TRUE((p.array() <= options.volume_max_m.array() + kTolM).all());
      lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    }
  }
  // Covers most of the volume on every axis.
  EXPECT_TRUE(((hi - lo).array() > 0.8 * (options.volume_max_m - options.volume_min_m).array()).all());
}

TEST(CalibrationCaptures, LFrameLiesOnTheFloorAtTheOrigin) {
  const PointTrack l = LFrame({});
  ASSERT_EQ(l.frames[0].size(), 4u);
  EXPECT_EQ(l.frames[0][0], Eigen::Vector3d(0, 0.007, 0));
  EXPECT_EQ(l.frames[0][1], Eigen::Vector3d(0.2, 0.007, 0));
  EXPECT_EQ(l.frames[0][2], Eigen::Vector3d(0.6, 0.007, 0));
  EXPECT_EQ(l.frames[0][3], Eigen::Vector3d(0, 0.007, 0.3));
  EXPECT_EQ(l.frames.front(), l.frames.back());
}

TEST(CalibrationCaptures, RejectsBadOptions) {
  WandOptions wand;
  wand.marker_positions_m = {0, 0.5, 0.2};
  EXPECT_THROW(WandWave(wand, 1), std::invalid_argument);
}

}  // namespace
}  // namespace mocap::sim
