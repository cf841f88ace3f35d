#include "reconstruct/reconstruction.h"

#include <array>
#include <cstdio>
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
  // Where marker 2 was seen by camera 0 alone, no sample anywhere near it: a gap, not a guess.
  constexpr double kNoGuessWithinM = 0.1;
  for (int f = 20; f <= 24; ++f) {
    for (int t = 0; t < r.trajectories.NumMarkers(); ++t) {
      if (const auto& sample = r.trajectories.At(f, t)) {
        EXPECT_GT((sample->position_in_world - s.truth[f][2]).norm(), kNoGuessWithinM) << "frame " << f;
      }
    }
  }
  // Its camera-0 blobs of those frames (one per frame) are claimed by no point.
  int alone = 0;
  for (std::size_t i = 0; i < s.is_ghost.size(); ++i) {
    const int f = s.take.observations.FrameOf(i);
    const Observation2d& o = s.take.observations[i];
    if (f < 20 || f > 24 || s.is_ghost[i] || o.camera != 0) continue;
    const Eigen::Vector2d p2 = *s.rig.cameras[0].Project(s.truth[f][2]);
    if ((o.pixel_px - p2).norm() > 1) continue;
    ++alone;
    EXPECT_EQ(r.use_of_observation[i], ObservationUse::kUnused) << "frame " << f;
  }
  EXPECT_EQ(alone, 5);
}

// Two markers of 14 mm that camera 0 sees one behind the other, 0.3 m apart in depth and 1.2 px apart in its
// image, for every frame; no noise. Camera 0 records them as one blob by the simulator's merge rule
// (sim/observation_synthesis.h: area-weighted centroid, diameter the root of the sum of squares); the other
// seven cameras see both apart. Every blob carries its diameter.
struct MergedScene {
  CameraRig rig = testing::RingRig(8);
  Take take;
  std::vector<std::array<Eigen::Vector3d, 2>> truth;  // [frame][marker]
  std::vector<int> marker_of_observation;             // -1 for the merged blob.
};

MergedScene MakeMergedScene() {
  constexpr double kDiameterM = 0.014, kBehindM = 0.3, kImageGapPx = 1.2;
  MergedScene s;
  constexpr int kFrames = 30;
  s.take.frame_rate_hz = 100;
  s.take.num_frames = kFrames;
  for (const Camera& c : s.rig.cameras) s.take.cameras.push_back(c.name);
  const Camera& cam0 = s.rig.cameras[0];
  const Eigen::Vector3d centre0 = cam0.cam_from_world.Inverse().translation;
  for (int f = 0; f < kFrames; ++f) {
    const double a = 0.01 * f;
    const Eigen::Vector3d p(0.3 * std::cos(a), 1.2 + 0.1 * a, 0.3 * std::sin(a));
    // Behind p along camera 0's ray, moved sideways by kImageGapPx in its image.
    const Eigen::Vector3d ray = (p - centre0).normalized();
    const Eigen::Vector3d side = ray.cross(Eigen::Vector3d::UnitY()).normalized();
    const double depth_m = (p - centre0).norm() + kBehindM;
    s.truth.push_back({p, centre0 + ray * depth_m + side * kImageGapPx * depth_m / cam0.fx_px()});
    for (int c = 0; c < s.rig.NumCameras(); ++c) {
      const Camera& cam = s.rig.cameras[c];
      Eigen::Vector2d pixels[2];
      double diameters[2];
      for (int m = 0; m < 2; ++m) {
        pixels[m] = *cam.Project(s.truth[f][m]);
        diameters[m] = cam.fx_px() * kDiameterM / (cam.cam_from_world * s.truth[f][m]).z();
      }
      Observation2d o;
      o.camera = static_cast<std::uint16_t>(c);
      if (c == 0) {
        const double w0 = diameters[0] * diameters[0], w1 = diameters[1] * diameters[1];
        o.pixel_px = (w0 * pixels[0] + w1 * pixels[1]) / (w0 + w1);
        o.SetDiameterPx(std::sqrt(w0 + w1));
        s.take.observations.Add(f, o);
        s.marker_of_observation.push_back(-1);
        continue;
      }
      for (int m = 0; m < 2; ++m) {
        o.pixel_px = pixels[m];
        o.SetDiameterPx(diameters[m]);
        s.take.observations.Add(f, o);
        s.marker_of_observation.push_back(m);
      }
    }
  }
  return s;
}

// Per frame, the largest distance of a true marker from the nearest output sample.
double WorstMarkerErrorM(const MergedScene& s, const Reconstruction& r) {
  double worst = 0;
  for (int f = 0; f < s.take.num_frames; ++f) {
    for (const Eigen::Vector3d& p : s.truth[f]) {
      double nearest = 1e9;
      for (int t = 0; t < r.trajectories.NumMarkers(); ++t) {
        if (const auto& sample = r.trajectories.At(f, t))
          nearest = std::min(nearest, (sample->position_in_world - p).norm());
      }
      worst = std::max(worst, nearest);
    }
  }
  return worst;
}

TEST(Reconstruction, FlagsAMergedBlobAndSolvesWithoutIt) {
  const MergedScene s = MakeMergedScene();
  const Reconstruction r = ReconstructTake(s.take, s.rig, ReconstructionOptions{});
  ASSERT_TRUE(r.summary.IsUsable()) << r.summary.message;
  ASSERT_EQ(r.trajectories.NumMarkers(), 2) << r.summary.BriefReport();
  for (std::size_t i = 0; i < s.marker_of_observation.size(); ++i) {
    // The merged blob is 1.36x the nearer marker's diameter (sqrt(1 + (3.7 / 4.0)^2)): flagged, and left
    // out since seven views remain; a single marker's blob is 1.0x: used.
    const ObservationUse expected =
        s.marker_of_observation[i] < 0 ? ObservationUse::kMergedLeftOut : ObservationUse::kUsed;
    EXPECT_EQ(r.use_of_observation[i], expected) << "observation " << i;
  }
  EXPECT_EQ(r.summary.num_merged_left_out, s.take.num_frames);
  EXPECT_EQ(r.summary.cameras[0].merged, s.take.num_frames);
  EXPECT_EQ(r.summary.cameras[0].used, 0);
  // Noise-free views: the solve reaches machine precision.
  constexpr double kMaxExactErrorM = 1e-12;
  const double worst_m = WorstMarkerErrorM(s, r);
  std::printf("worst marker error with the merged blob left out: %.3g m\n", worst_m);
  EXPECT_LT(worst_m, kMaxExactErrorM);
}

TEST(Reconstruction, AnUnflaggedMergedBlobPullsItsPoint) {
  const MergedScene s = MakeMergedScene();
  ReconstructionOptions options;
  options.merged_diameter_factor = 1e6;  // Never flags.
  const Reconstruction r = ReconstructTake(s.take, s.rig, options);
  ASSERT_TRUE(r.summary.IsUsable()) << r.summary.message;
  EXPECT_EQ(r.summary.num_merged_left_out + r.summary.num_merged_used, 0);
  // The merged centroid is 0.55 px from the nearer marker (1.2 px times the farther one's area share, 0.46),
  // inside the 1 px view threshold: it stays in the nearer marker's solve. One view of eight off by 0.55 px
  // moves the point by at least 1/8 of it in that view, 0.07 px = 0.2 mm at 4 m and 1400 px: 20 um is far
  // below that and far above the exact solve's error.
  constexpr double kMinPullM = 20e-6;
  const double worst_m = WorstMarkerErrorM(s, r);
  std::printf("worst marker error with the merged blob in the solve: %.3g m\n", worst_m);
  EXPECT_GT(worst_m, kMinPullM);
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
  EXPECT_NE(r.summary.message.find("no observations"), std::string::npos) << r.summary.message;
}

TEST(Reconstruction, TakeOfZeroFramesFailsWithAMessage) {
  Scene s = MakeScene(0);
  s.take.observations = ObservationsByFrame();
  s.take.num_frames = 0;
  const Reconstruction r = ReconstructTake(s.take, s.rig, ReconstructionOptions{});
  EXPECT_EQ(r.summary.termination, Termination::kFailed);
  EXPECT_NE(r.summary.message.find("no frames"), std::string::npos) << r.summary.message;
  EXPECT_EQ(r.trajectories.NumFrames(), 0);
}

}  // namespace
}  // namespace mocap
