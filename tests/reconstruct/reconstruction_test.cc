#include "reconstruct/reconstruction.h"

#include <random>

#include <gtest/gtest.h>

#include "tests/reconstruct/ring_rig.h"

namespace mocap {
namespace {

// Three markers circling the rig's centre at different heights and speeds, seen by every camera with
// 0.1 px noise, plus `ghosts_per_camera` random blobs per camera and frame. Marker 2 is hidden from all
// cameras but one in frames [20, 24].
struct Scene {
  CameraRig rig = testing::RingRig(8);
  Take take;
  std::vector<std::vector<Eigen::Vector3d>> truth;  // [frame][marker]
  std::vector<bool> is_ghost;                       // Per observation.
};

Scene MakeScene(int ghosts_per_camera) {
  Scene s;
  constexpr int kFrames = 60;
  s.take.frame_rate_hz = 100;
  s.take.num_frames = kFrames;
  for (const Camera& c : s.rig.cameras) s.take.cameras.push_back(c.name);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 0.1);
  std::uniform_real_distribution<double> x(0, 1919), y(0, 1079);
  for (int f = 0; f < kFrames; ++f) {
    std::vector<Eigen::Vector3d> points;
    for (int m = 0; m < 3; ++m) {
      const double a = 0.02 * (m + 1) * f + m;
      points.emplace_back(0.8 * std::cos(a), 0.5 + 0.4 * m, 0.8 * std::sin(a));
    }
    s.truth.push_back(points);
    for (int c = 0; c < s.rig.NumCameras(); ++c) {
      for (int m = 0; m < 3; ++m) {
        if (m == 2 && f >= 20 && f <= 24 && c != 0) continue;
        Observation2d o;
        o.camera = static_cast<std::uint16_t>(c);
        o.pixel_px = *s.rig.cameras[c].Project(points[m]) + Eigen::Vector2d(noise(rng), noise(rng));
        s.take.observations.Add(f, o);
        s.is_ghost.push_back(false);
      }
      for (int g = 0; g < ghosts_per_camera; ++g) {
        Observation2d o;
        o.camera = static_cast<std::uint16_t>(c);
        o.pixel_px = {x(rng), y(rng)};
        s.take.observations.Add(f, o);
        s.is_ghost.push_back(true);
      }
    }
  }
  return s;
}

TEST(Reconstruction, TracksEveryMarkerAndLeavesGhostsAndHiddenFramesOut) {
  const Scene s = MakeScene(3);
  const Reconstruction r = ReconstructTake(s.take, s.rig, ReconstructionOptions{});
  ASSERT_TRUE(r.summary.IsUsable()) << r.summary.message;
  // Markers 0 and 1 are one track each; marker 2 ends at its gap (seen by one camera: a gap, not a guess) and
  // comes back as a new track.
  ASSERT_EQ(r.trajectories.NumMarkers(), 4) << r.summary.BriefReport();
  for (std::size_t i = 0; i < s.is_ghost.size(); ++i) {
    if (s.is_ghost[i]) {
      EXPECT_EQ(r.track_of_observation[i], -1) << "ghost " << i << " was used";
    }
  }
  // 0.1 px over 8 cameras at ~4 m: ~0.1 mm; 1 mm bounds every sample.
  constexpr double kMaxErrorM = 1e-3;
  for (int f = 0; f < s.take.num_frames; ++f) {
    int present = 0;
    for (int t = 0; t < r.trajectories.NumMarkers(); ++t) {
      const auto& sample = r.trajectories.At(f, t);
      if (!sample) continue;
      ++present;
      double nearest = 1e9;
      for (const Eigen::Vector3d& p : s.truth[f])
        nearest = std::min(nearest, (sample->position_in_world - p).norm());
      EXPECT_LT(nearest, kMaxErrorM) << "frame " << f;
      EXPECT_GE(sample->cameras->Size(), 2);
    }
    EXPECT_EQ(present, f >= 20 && f <= 24 ? 2 : 3) << "frame " << f;
  }
}

TEST(Reconstruction, UnknownCameraIsNamed) {
  Scene s = MakeScene(0);
  s.take.cameras[3] = "camX";
  try {
    ReconstructTake(s.take, s.rig, ReconstructionOptions{});
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("camX"), std::string::npos) << e.what();
  }
}

TEST(Reconstruction, EmptyTakeFailsWithAMessage) {
  Scene s = MakeScene(0);
  s.take.observations = ObservationsByFrame();
  const Reconstruction r = ReconstructTake(s.take, s.rig, ReconstructionOptions{});
  EXPECT_EQ(r.summary.termination, Termination::kFailed);
  EXPECT_FALSE(r.summary.message.empty());
}

}  // namespace
}  // namespace mocap
