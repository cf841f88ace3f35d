#include "reconstruct/labelled_triangulation.h"

#include <random>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/reconstruct/ring_rig.h"

namespace mocap {
namespace {

using ::testing::HasSubstr;

// Two labels moving through the ring's centre, seen by every camera of a 6-camera ring, weights 0.9.
struct LabelledScene {
  CameraRig rig = testing::RingRig(6);
  Take take;
  std::vector<std::vector<Eigen::Vector3d>> truth;  // [frame][label].
};

LabelledScene MakeLabelledScene(double noise_px = 0, int num_frames = 5) {
  LabelledScene s;
  s.take.frame_rate_hz = 100;
  s.take.num_frames = num_frames;
  for (const Camera& c : s.rig.cameras) s.take.cameras.push_back(c.name);
  s.take.AddLabel("head");
  s.take.AddLabel("toe");
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, noise_px);
  for (int f = 0; f < num_frames; ++f) {
    // Inside the ring (radius 4 m) for any number of frames.
    s.truth.push_back({Eigen::Vector3d(0.4 * std::sin(0.1 * f), 1.7, -0.2),
                       Eigen::Vector3d(-0.3, 0.05, 0.4 * std::cos(0.1 * f))});
    for (int c = 0; c < s.rig.NumCameras(); ++c) {
      for (int l = 0; l < 2; ++l) {
        Observation2d o;
        o.camera = static_cast<std::uint16_t>(c);
        o.label = l;
        o.weight = 0.9f;
        o.pixel_px = *s.rig.cameras[c].Project(s.truth[f][l]);
        if (noise_px > 0) o.pixel_px += Eigen::Vector2d(noise(rng), noise(rng));
        s.take.observations.Add(f, o);
      }
    }
  }
  return s;
}

TEST(LabelledTriangulation, NoiseFreeViewsGiveTheTruthToMachinePrecision) {
  const LabelledScene s = MakeLabelledScene();
  const LabelledTrajectories r = TriangulateLabelledTake(s.take, s.rig, {});
  ASSERT_TRUE(r.summary.IsUsable()) << r.summary.message;
  // Points within 2 m of the origin, coordinates of a few metres: the DLT's SVD loses a few ulps per step.
  constexpr double kMachineM = 1e-12;
  EXPECT_EQ(r.summary.num_points, 10);
  EXPECT_EQ(r.summary.num_gaps, 0);
  for (int f = 0; f < 5; ++f) {
    for (int l = 0; l < 2; ++l) {
      const auto& sample = r.markers.At(f, l);
      ASSERT_TRUE(sample);
      EXPECT_LT((sample->position_in_world - s.truth[f][l]).norm(), kMachineM);
      EXPECT_EQ(sample->cameras->Size(), 6);
      EXPECT_LT(*sample->residual_m, kMachineM);
    }
  }
  EXPECT_EQ(r.markers.MarkerNames(), (std::vector<std::string>{"head", "toe"}));
}

TEST(LabelledTriangulation, NoisyViewsLandWithinWhatTheNoiseAllows) {
  constexpr double kNoisePx = 0.5;
  const LabelledScene s = MakeLabelledScene(kNoisePx, 200);
  const LabelledTrajectories r = TriangulateLabelledTake(s.take, s.rig, {});
  double sum_sq = 0;
  for (int f = 0; f < 200; ++f) {
    for (int l = 0; l < 2; ++l)
      sum_sq += (r.markers.At(f, l)->position_in_world - s.truth[f][l]).squaredNorm();
  }
  // 0.5 px at 4 m with f = 1400 px is sigma = 1.4 mm across a ray. Twelve such measurements (6 cameras x 2
  // axes) around the point fix its 3 coordinates with a 3-D RMS of about sigma x 3 / sqrt(12) = 1.2 mm for
  // the least-squares point; the equal-weight DLT is close to it. The bound allows 60% more; the RMS of 400
  // points is known to ~5%.
  constexpr double kMaxRmsM = 2e-3;
  EXPECT_LT(std::sqrt(sum_sq / 400), kMaxRmsM);
  EXPECT_GT(std::sqrt(sum_sq / 400), 0.1 * kMaxRmsM);  // The noise is there: the test can fail both ways.
}

TEST(LabelledTriangulation, ACameraFarOffIsExcludedAndTheRestGiveThePoint) {
  LabelledScene s = MakeLabelledScene();
  // Camera 2 sees frame 1's head 60 px off: the mean error of all six is about 60 / 6 px or more.
  for (Observation2d& o : s.take.observations.Frame(1)) {
    if (o.camera == 2 && o.label == 0) o.pixel_px.x() += 60;
  }
  LabelledTriangulationOptions options;
  options.max_reprojection_px = 2;
  const LabelledTrajectories r = TriangulateLabelledTake(s.take, s.rig, options);
  const auto& sample = r.markers.At(1, 0);
  ASSERT_TRUE(sample);
  EXPECT_FALSE(sample->cameras->Contains(2));
  EXPECT_EQ(sample->cameras->Size(), 5);
  EXPECT_LT((sample->position_in_world - s.truth[1][0]).norm(), 1e-12);
  EXPECT_EQ(r.summary.num_views_excluded, 1);
}

TEST(LabelledTriangulation, WeakViewsAndASingleCameraGiveAGapNotAGuess) {
  LabelledScene s = MakeLabelledScene();
  for (Observation2d& o : s.take.observations.Frame(2)) {
    if (o.label == 1 && o.camera != 0) o.weight = 0.1f;  // Only camera 0 sees the toe confidently.
  }
  const LabelledTrajectories r = TriangulateLabelledTake(s.take, s.rig, {});
  EXPECT_FALSE(r.markers.At(2, 1));
  EXPECT_TRUE(r.markers.At(2, 0));
  EXPECT_EQ(r.summary.num_gaps, 1);
  EXPECT_EQ(r.summary.num_views_too_weak, 5);
}

TEST(LabelledTriangulation, ViewsThatDisagreeEverywhereGiveAGap) {
  LabelledScene s = MakeLabelledScene();
  int k = 0;
  for (Observation2d& o : s.take.observations.Frame(3)) {
    if (o.label == 0) o.pixel_px.y() += 100.0 * (k++ % 3);  // No two cameras agree with the third.
  }
  LabelledTriangulationOptions options;
  options.max_reprojection_px = 1;
  options.min_num_cameras = 5;
  const LabelledTrajectories r = TriangulateLabelledTake(s.take, s.rig, options);
  EXPECT_FALSE(r.markers.At(3, 0));
}

TEST(LabelledTriangulation, ACameraTheRigLacksIsAnError) {
  LabelledScene s = MakeLabelledScene();
  s.take.cameras[4] = "cam99";
  try {
    TriangulateLabelledTake(s.take, s.rig, {}, "walk");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("walk"));
    EXPECT_THAT(e.what(), HasSubstr("cam99"));
  }
}

TEST(LabelledTriangulation, AnEmptyTakeIsAnError) {
  const CameraRig rig = testing::RingRig(3);
  Take take;
  take.frame_rate_hz = 60;
  take.cameras = {"cam1"};
  EXPECT_THROW(TriangulateLabelledTake(take, rig, {}), Error);  // No frames.
  take.num_frames = 3;
  EXPECT_THROW(TriangulateLabelledTake(take, rig, {}), Error);  // No labels.
  take.AddLabel("head");
  EXPECT_THROW(TriangulateLabelledTake(take, rig, {}), Error);  // No observation.
}

TEST(LabelledTriangulation, BadOptionsAreRejected) {
  const LabelledScene s = MakeLabelledScene();
  EXPECT_THROW(TriangulateLabelledTake(s.take, s.rig, {.min_weight = 2}), std::invalid_argument);
  EXPECT_THROW(TriangulateLabelledTake(s.take, s.rig, {.max_reprojection_px = 0}), std::invalid_argument);
  EXPECT_THROW(TriangulateLabelledTake(s.take, s.rig, {.min_num_cameras = 1}), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
