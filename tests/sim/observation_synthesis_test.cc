#include "sim/observation_synthesis.h"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "sim/random.h"
#include "sim/rig_generator.h"

namespace mocap::sim {
namespace {

// One camera at (0, 1, 5) looking at (0, 1, 0), 1000 x 800 px, f = 800 px, with distortion.
CameraRig OneCamera() {
  Camera c;
  c.name = "cam01";
  c.width_px = 1000;
  c.height_px = 800;
  c.fx_px() = c.fy_px() = 800;
  c.cx_px() = 499.5;
  c.cy_px() = 399.5;
  c.SetDistortion({-0.08, 0.03, 0.0005, -0.0003, 0});
  c.cam_from_world = LookAt({0, 1, 5}, {0, 1, 0});
  CameraRig rig;
  rig.cameras.push_back(c);
  return rig;
}

// Points spread over a 2 x 1.5 m grid, 10 cm apart (far apart in the image: no merging).
std::vector<Eigen::Vector3d> Grid() {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 20; ++i) {
    for (int j = 0; j < 15; ++j) points.emplace_back(-1.0 + 0.1 * i, 0.3 + 0.1 * j, 0.02 * ((i + j) % 3));
  }
  return points;
}

SynthesizedTake Synthesize(const CameraRig& rig, const ObservationOptions& options, int frames,
                           const std::vector<Eigen::Vector3d>& points,
                           const std::vector<WorldCapsule>& occluders = {}, double diameter_m = 0.014) {
  ObservationSynthesizer synth(rig, options, 120, 42, "test");
  const std::vector<double> diameters(points.size(), diameter_m);
  for (int f = 0; f < frames; ++f) synth.AddFrame(points, diameters, occluders);
  return synth.Finish();
}

TEST(ObservationSynthesis, NoiseFreeBlobsAreTheProjections) {
  const CameraRig rig = OneCamera();
  const auto points = Grid();
  const SynthesizedTake st = Synthesize(rig, {}, 2, points);
  constexpr double kMaxErrorPx = 1e-9;
  ASSERT_EQ(st.take.observations.size(), 2 * points.size());
  for (std::size_t i = 0; i < st.blobs.size(); ++i) {
    ASSERT_EQ(st.blobs[i].kind, BlobKind::kMarker);
    ASSERT_EQ(st.blobs[i].points.size(), 1u);
    const Eigen::Vector2d projected = *rig.cameras[0].Project(points[st.blobs[i].points[0]]);
    EXPECT_LT((st.take.observations[i].pixel_px - projected).norm(), kMaxErrorPx);
    EXPECT_EQ(st.take.observations[i].label, Observation2d::kUnlabelled);
  }
}

TEST(ObservationSynthesis, NoiseHasTheConfiguredStandardDeviation) {
  const CameraRig rig = OneCamera();
  const auto points = Grid();
  ObservationOptions options;
  options.noise_px = 0.3;
  // 300 points x 40 frames x 2 axes = 24000 samples: the relative standard error of the std estimate is
  // 1 / sqrt(2 n) = 0.46%; the band is four standard errors (1.8%), so a sigma off by 2% fails.
  const SynthesizedTake st = Synthesize(rig, options, 40, points);
  double sum = 0, sum2 = 0;
  int n = 0;
  for (std::size_t i = 0; i < st.blobs.size(); ++i) {
    const Eigen::Vector2d e =
        st.take.observations[i].pixel_px - *rig.cameras[0].Project(points[st.blobs[i].points[0]]);
    for (int k = 0; k < 2; ++k) sum += e[k], sum2 += e[k] * e[k], ++n;
  }
  ASSERT_EQ(n, 24000);
  const double mean = sum / n;
  const double std = std::sqrt(sum2 / n - mean * mean);
  const double max_std_error_px = 4 * 0.3 / std::sqrt(2.0 * n);
  const double max_mean_error_px = 4 * 0.3 / std::sqrt(n);
  EXPECT_NEAR(std, 0.3, max_std_error_px) << "measured " << std;
  EXPECT_NEAR(mean, 0, max_mean_error_px);
}

TEST(ObservationSynthesis, DropoutHappensAtTheConfiguredRate) {
  const CameraRig rig = OneCamera();
  ObservationOptions options;
  options.dropout_rate = 0.1;
  const SynthesizedTake st = Synthesize(rig, options, 50, Grid());
  const double blobs = static_cast<double>(st.counts.single_blobs);
  ASSERT_EQ(blobs, 15000);
  // Binomial: sd of the count = sqrt(n p (1 - p)) = 36.7; allow 4 sd.
  EXPECT_NEAR(st.counts.dropped_blobs, 0.1 * blobs, 4 * std::sqrt(blobs * 0.1 * 0.9));
  EXPECT_EQ(st.take.observations.size(), blobs - st.counts.dropped_blobs);
  int dropped_in_truth = 0;
  for (const HiddenTruth& h : st.hidden) dropped_in_truth += h.reason == HiddenReason::kDropped;
  EXPECT_EQ(dropped_in_truth, st.counts.dropped_blobs);
}

TEST(ObservationSynthesis, GhostsAndReflectionsHappenAtTheConfiguredRates) {
  const CameraRig rig = OneCamera();
  ObservationOptions options;
  options.ghost_rate = 0.5;
  options.reflection_rate = 0.02;
  options.reflection_min_frames = 5;
  options.reflection_max_frames = 15;
  const int frames = 4000;
  const SynthesizedTake st = Synthesize(rig, options, frames, {{0, 1, 0}});
  // Poisson counts: sd = sqrt(mean); allow 4 sd.
  EXPECT_NEAR(st.counts.ghosts, 0.5 * frames, 4 * std::sqrt(0.5 * frames));
  EXPECT_NEAR(st.counts.reflections_started, 0.02 * frames, 4 * std::sqrt(0.02 * frames));
  int ghosts = 0, reflection_blobs = 0;
  std::map<int, int> frames_per_reflection;
  for (const BlobTruth& b : st.blobs) {
    ghosts += b.kind == BlobKind::kGhost;
    if (b.kind == BlobKind::kReflection) {
      ++reflection_blobs;
      ++frames_per_reflection[b.reflection_id];
      EXPECT_TRUE(b.points.empty());
    }
  }
  EXPECT_EQ(ghosts, st.counts.ghosts);
  EXPECT_EQ(reflection_blobs, st.counts.reflection_blobs);
  // Reflections persist: each lasts 5..15 frames (those still running at the end may be cut short).
  int complete = 0;
  for (const auto& [id, n] : frames_per_reflection) {
    EXPECT_LE(n, 15);
    complete += n >= 5;
  }
  EXPECT_GE(complete, static_cast<int>(frames_per_reflection.size()) - 3);
}

TEST(ObservationSynthesis, CloseBlobsMergeAtTheirAreaWeightedCentroid) {
  const CameraRig rig = OneCamera();
  // At 5 m a 14 mm marker is 800 * 0.014 / 5 = 2.24 px wide; 1 mm apart = 0.16 px: merged. 10 cm apart: not.
  const std::vector<Eigen::Vector3d> points = {{0, 1, 0}, {0.001, 1, 0}, {0.1, 1, 0}};
  const SynthesizedTake st = Synthesize(rig, {}, 1, points);
  ASSERT_EQ(st.take.observations.size(), 2u);
  EXPECT_EQ(st.counts.merged_blobs, 1);
  EXPECT_EQ(st.counts.merged_points, 2);
  for (std::size_t i = 0; i < st.blobs.size(); ++i) {
    if (st.blobs[i].kind != BlobKind::kMerged) continue;
    EXPECT_EQ(st.blobs[i].points, (std::vector<int>{0, 1}));
    const Eigen::Vector2d p0 = *rig.cameras[0].Project(points[0]), p1 = *rig.cameras[0].Project(points[1]);
    // Equal depths: equal areas, so the centroid is the midpoint.
    EXPECT_LT((st.take.observations[i].pixel_px - 0.5 * (p0 + p1)).norm(), 1e-6);
  }
  ObservationOptions no_merge;
  no_merge.merging = false;
  EXPECT_EQ(Synthesize(rig, no_merge, 1, points).take.observations.size(), 3u);
}

TEST(ObservationSynthesis, AMarkerBehindTheTorsoIsNotObserved) {
  const CameraRig rig = OneCamera();
  // A torso capsule between the camera (z = 5) and a back marker (z = -0.13); a chest marker in front of it.
  const WorldCapsule torso{{0, 0.9, 0}, {0, 1.3, 0}, 0.12, 2};
  const std::vector<Eigen::Vector3d> points = {{0, 1.1, -0.135}, {0, 1.1, 0.135}};
  const SynthesizedTake st = Synthesize(rig, {}, 1, points, {torso});
  ASSERT_EQ(st.take.observations.size(), 1u);
  EXPECT_EQ(st.blobs[0].points, std::vector<int>{1});
  ASSERT_EQ(st.hidden.size(), 1u);
  EXPECT_EQ(st.hidden[0].point, 0);
  EXPECT_EQ(st.hidden[0].reason, HiddenReason::kOccluded);
  EXPECT_EQ(st.hidden[0].occluder_segment, 2);
  EXPECT_EQ(st.counts.occluded, 1);
  ObservationOptions see_through;
  see_through.occlusion = false;
  see_through.merging = false;  // On the optical axis both project to the same pixel.
  EXPECT_EQ(Synthesize(rig, see_through, 1, points, {torso}).take.observations.size(), 2u);
}

TEST(ObservationSynthesis, PointsBehindOrOutsideTheImageAreDropped) {
  const CameraRig rig = OneCamera();
  const std::vector<Eigen::Vector3d> points = {{0, 1, 6}, {5, 1, 0}, {0, 1, 0}};
  const SynthesizedTake st = Synthesize(rig, {}, 1, points);
  EXPECT_EQ(st.counts.behind, 1);
  EXPECT_EQ(st.counts.outside, 1);
  EXPECT_EQ(st.take.observations.size(), 1u);
}

// The simulator records only directions inside the camera's InvertibleRegion (core/camera.h). With k1 = -0.3
// the region's disc ends at r = sqrt(0.5 / 0.9) = 0.745: the direction (0.7, 0.55) (r = 0.89) lies inside
// the widened field of view (0.75 x 0.6) and projects into the image, yet is outside the region.
TEST(ObservationSynthesis, DirectionsOutsideTheInvertibleRegionAreOutside) {
  CameraRig rig = OneCamera();
  rig.cameras[0].SetDistortion({-0.3, 0, 0, 0, 0});
  const Camera& camera = rig.cameras[0];
  const Rigid3d world_from_cam = camera.cam_from_world.Inverse();
  const Eigen::Vector3d beyond = world_from_cam * Eigen::Vector3d(0.7 * 4, 0.55 * 4, 4);
  const Eigen::Vector3d inside = world_from_cam * Eigen::Vector3d(0.3 * 4, 0.2 * 4, 4);
  ASSERT_TRUE(camera.InImage(*camera.Project(beyond)));
  ASSERT_FALSE(camera.InvertibleRegion().Contains({0.7, 0.55}));
  const SynthesizedTake st = Synthesize(rig, {}, 1, {beyond, inside});
  EXPECT_EQ(st.counts.outside, 1);
  ASSERT_EQ(st.take.observations.size(), 1u);
  EXPECT_EQ(st.blobs[0].points, std::vector<int>{1});
}

// obs.csv's diameter_px and take.json's image_size_px come from here.
TEST(ObservationSynthesis, EveryBlobCarriesItsDiameterAndTheTakeItsImageSizes) {
  const CameraRig rig = OneCamera();
  ObservationOptions options;
  options.ghost_rate = 0.5;
  options.reflection_rate = 0.05;
  const SynthesizedTake st = Synthesize(rig, options, 200, Grid());
  ASSERT_EQ(st.take.image_sizes.size(), 1u);
  EXPECT_EQ(st.take.ImageSizeOf(0), (ImageSize{1000, 800}));
  std::map<int, double> reflection_diameter;
  int ghosts = 0;
  for (std::size_t i = 0; i < st.blobs.size(); ++i) {
    const BlobTruth& b = st.blobs[i];
    const auto diameter = st.take.observations[i].DiameterPx();
    ASSERT_TRUE(diameter.has_value()) << i;
    EXPECT_EQ(*diameter, static_cast<double>(static_cast<float>(b.diameter_px))) << i;
    if (b.kind == BlobKind::kMarker) {
      EXPECT_GE(b.diameter_px, options.min_blob_diameter_px);
    } else if (b.kind == BlobKind::kGhost || b.kind == BlobKind::kReflection) {
      EXPECT_GE(b.diameter_px, options.ghost_diameter_min_px);
      EXPECT_LE(b.diameter_px, options.ghost_diameter_max_px);
      ghosts += b.kind == BlobKind::kGhost;
    }
    if (b.kind == BlobKind::kReflection) {
      const auto [it, added] = reflection_diameter.emplace(b.reflection_id, b.diameter_px);
      EXPECT_EQ(it->second, b.diameter_px) << "a reflection keeps its size";
    }
  }
  EXPECT_GT(ghosts, 50);
  EXPECT_GT(reflection_diameter.size(), 3u);
}

TEST(ObservationSynthesis, BlobsOfACameraFrameAreShuffled) {
  const CameraRig rig = OneCamera();
  const SynthesizedTake st = Synthesize(rig, {}, 1, Grid());
  int in_order = 0;
  for (std::size_t i = 0; i < st.blobs.size(); ++i) in_order += st.blobs[i].points[0] == static_cast<int>(i);
  EXPECT_LT(in_order, 10);
}

TEST(ObservationSynthesis, SegmentDistanceTest) {
  EXPECT_TRUE(SegmentsCloserThan({0, 0, 0}, {0, 0, 10}, {-1, 0.05, 5}, {1, 0.05, 5}, 0.06));
  EXPECT_FALSE(SegmentsCloserThan({0, 0, 0}, {0, 0, 10}, {-1, 0.07, 5}, {1, 0.07, 5}, 0.06));
  EXPECT_FALSE(SegmentsCloserThan({0, 0, 0}, {0, 0, 4}, {-1, 0, 5}, {1, 0, 5}, 0.5));  // Beyond the end.
}

TEST(ObservationSynthesis, RejectsBadOptions) {
  ObservationOptions options;
  options.dropout_rate = 1.5;
  EXPECT_THROW(ObservationSynthesizer(OneCamera(), options, 120, 1, "x"), std::invalid_argument);
}

}  // namespace
}  // namespace mocap::sim
