#include "reconstruct/blob_detection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "sim/image_rendering.h"
#include "sim/random.h"

namespace mocap {
namespace {

// A 16-bit image of Gaussian spots (sigma_px each) over a flat background, no noise: sampled at integers, a
// Gaussian of sigma >= 1 px keeps its centroid to exp(-2 pi^2 sigma^2) < 3e-9 px (the sampled sum's first
// Fourier alias), and rounding to 16-bit levels moves it by at most ~0.5 / 40000 of the spot's weight.
GreyImage GaussianSpots(int w, int h, const std::vector<Eigen::Vector2d>& centres, double sigma_px) {
  constexpr double kBackground = 1000, kAmplitude = 40000;
  GreyImage image(w, h, 16);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      double v = kBackground;
      for (const Eigen::Vector2d& c : centres) {
        v += kAmplitude * std::exp(-0.5 * (Eigen::Vector2d(x, y) - c).squaredNorm() / (sigma_px * sigma_px));
      }
      image.At(x, y) = static_cast<std::uint16_t>(std::lround(v));
    }
  }
  return image;
}

TEST(BlobDetection, FindsGaussianSpotsAtTheirSubPixelCentres) {
  constexpr double kMaxCentreErrorPx = 1e-4;
  const std::vector<Eigen::Vector2d> centres = {{20.3, 15.7}, {60.5, 15.5}, {40.12, 45.91}, {80.77, 50.05}};
  BlobDetectionOptions options;
  options.centroid_margin_px = 6;  // 6 px ~ 4 sigma past the cut: the tail beyond holds < 1e-4 of the spot.
  BlobDetectionCounts counts;
  const std::vector<DetectedBlob> blobs =
      DetectBlobs(GaussianSpots(100, 70, centres, 1.5), options, nullptr, &counts);
  ASSERT_EQ(blobs.size(), centres.size());
  EXPECT_EQ(counts.found, 4);
  EXPECT_EQ(counts.background, 1000);
  EXPECT_EQ(counts.noise, 0);
  for (const Eigen::Vector2d& c : centres) {
    double best = 1e9;
    for (const DetectedBlob& b : blobs) best = std::min(best, (b.centre_px - c).norm());
    EXPECT_LT(best, kMaxCentreErrorPx) << c.transpose();
  }
  // A Gaussian's volume over its peak is 2 pi sigma^2: the equivalent diameter is sqrt(8) sigma at the
  // shared peak level, which is the median of the spots' brightest pixels (the pixel nearest each centre).
  std::vector<double> peaks;
  for (const Eigen::Vector2d& c : centres) {
    const Eigen::Vector2d offset = c - c.array().round().matrix();
    peaks.push_back(std::exp(-0.5 * offset.squaredNorm() / (1.5 * 1.5)));
  }
  std::sort(peaks.begin(), peaks.end());
  const double expected_diameter = std::sqrt(8.0) * 1.5 / std::sqrt(peaks[peaks.size() / 2]);
  for (const DetectedBlob& b : blobs) {
    // The shape comes from the ~40 pixels above the threshold (a cut at r ~ 3.5 px): their grid, not the
    // spot, makes it slightly anisotropic (0.97 at worst here), far from merged_axis_ratio.
    EXPECT_GT(b.axis_ratio, 0.95);
    EXPECT_FALSE(b.merged);
    EXPECT_FALSE(b.partly_hidden);
    EXPECT_NEAR(b.diameter_px, expected_diameter, 1e-3);
  }
}

// Renders isolated discs (one per 24 px cell, random sub-pixel centre and diameter) with the simulator's
// renderer and returns the image with its truth.
struct BlobScene {
  GreyImage image;
  std::vector<sim::Disc> discs;
};

BlobScene IsolatedDiscs(std::mt19937_64& rng, double min_d, double max_d) {
  constexpr int kCell = 24, kCols = 12, kRows = 8;
  BlobScene s;
  for (int r = 0; r < kRows; ++r) {
    for (int col = 0; col < kCols; ++col) {
      s.discs.push_back({Eigen::Vector2d(col * kCell + 12 + sim::Uniform(rng, -0.5, 0.5),
                                         r * kCell + 12 + sim::Uniform(rng, -0.5, 0.5)),
                         sim::Uniform(rng, min_d, max_d)});
    }
  }
  s.image = GreyImageFromImage8(sim::RenderDiscs(kCols * kCell, kRows * kCell, s.discs, {}, rng));
  return s;
}

const DetectedBlob* Nearest(const std::vector<DetectedBlob>& blobs, const Eigen::Vector2d& p,
                            double reach_px) {
  const DetectedBlob* best = nullptr;
  for (const DetectedBlob& b : blobs) {
    if ((b.centre_px - p).norm() < reach_px &&
        (!best || (b.centre_px - p).norm() < (best->centre_px - p).norm()))
      best = &b;
  }
  return best;
}

TEST(BlobDetection, CentresRenderedDiscsWithinTheNoiseBound) {
  // The renderer's noise predicts the centroid's spread: sigma_c = sigma * sqrt(sum over the window of
  // (x - c)^2) / W, W = (peak - background) * pi D^2 / 4 the blob's weight. With sigma = 2, amplitude 223
  // and a window of D + 1.4 + 2 x 2 px: D = 3 -> 0.029 px, D = 5 -> 0.016 px, D = 8 -> 0.010 px per axis,
  // i.e. ~0.03 px RMS in 2-D over D in [3, 8]; the acceptance bound is 0.05 px.
  constexpr double kMaxCentroidRmsPx = 0.05;
  // Diameter: the disc's tanh edge (w = 0.5) adds pi^3 w^2 / 12 px^2 to the area (header, step 5), the peak
  // level's noise bias (max of a blob's noisy plateau, ~ +1.5 sigma of 223) removes ~1.3% of it.
  constexpr double kMaxDiameterErrorPx = 0.15;
  constexpr double kMaxFalseMergedShare = 0.01;
  std::mt19937_64 rng(7);
  double sum_sq = 0, worst_diameter = 0;
  int n = 0, false_merged = 0;
  for (int image = 0; image < 6; ++image) {
    const BlobScene s = IsolatedDiscs(rng, 3, 8);
    const std::vector<DetectedBlob> blobs = DetectBlobs(s.image, {});
    ASSERT_EQ(blobs.size(), s.discs.size());
    for (const sim::Disc& d : s.discs) {
      const DetectedBlob* b = Nearest(blobs, d.centre_px, 2);
      ASSERT_NE(b, nullptr);
      sum_sq += (b->centre_px - d.centre_px).squaredNorm();
      const double expected =
          std::sqrt(d.diameter_px * d.diameter_px + std::pow(std::numbers::pi * 0.5, 2) / 3);
      worst_diameter = std::max(worst_diameter, std::abs(b->diameter_px - expected));
      false_merged += b->merged;
      ++n;
    }
  }
  const double rms = std::sqrt(sum_sq / n);
  std::printf("isolated discs: %d, centroid RMS %.4f px, worst diameter error %.3f px, false merged %d\n", n,
              rms, worst_diameter, false_merged);
  EXPECT_LT(rms, kMaxCentroidRmsPx);
  EXPECT_LT(worst_diameter, kMaxDiameterErrorPx);
  EXPECT_LE(false_merged, kMaxFalseMergedShare * n);
}

TEST(BlobDetection, FlagsOverlappingDiscsAsMerged) {
  // Two equal discs of diameter D whose centres are s apart have second moments D^2/16 + s^2/4 along their
  // line and D^2/16 across it: axis ratio 1/sqrt(1 + 4 s^2 / D^2) <= 0.71 for s >= D/2, below the default
  // merged_axis_ratio 0.8. The simulator merges spots closer than their mean diameter (s < D).
  constexpr double kMinFlaggedShare = 0.95;
  std::mt19937_64 rng(11);
  int pairs = 0, flagged = 0, single = 0;
  for (int image = 0; image < 4; ++image) {
    std::vector<sim::Disc> discs;
    for (int r = 0; r < 6; ++r) {
      for (int col = 0; col < 8; ++col) {
        const double d = sim::Uniform(rng, 4, 7), s = sim::Uniform(rng, 0.5, 1.0) * d;
        const double angle = sim::Uniform(rng, 0, std::numbers::pi);
        const Eigen::Vector2d c(col * 32 + 16 + sim::Uniform(rng, -0.5, 0.5), r * 32 + 16);
        const Eigen::Vector2d half = 0.5 * s * Eigen::Vector2d(std::cos(angle), std::sin(angle));
        discs.push_back({c - half, d});
        discs.push_back({c + half, d});
      }
    }
    const std::vector<DetectedBlob> blobs =
        DetectBlobs(GreyImageFromImage8(sim::RenderDiscs(256, 192, discs, {}, rng)), {});
    for (std::size_t i = 0; i < discs.size(); i += 2) {
      const DetectedBlob* b = Nearest(blobs, 0.5 * (discs[i].centre_px + discs[i + 1].centre_px), 2);
      ASSERT_NE(b, nullptr);
      ++pairs;
      flagged += b->merged;
    }
    single += static_cast<int>(blobs.size()) - 48;
  }
  std::printf("merged pairs: %d, flagged %d (%.1f%%)\n", pairs, flagged, 100.0 * flagged / pairs);
  EXPECT_EQ(single, 0);  // Each pair is one component.
  EXPECT_GE(flagged, kMinFlaggedShare * pairs);
}

TEST(BlobDetection, MaskHidesReflectionsAndFlagsBlobsItCuts) {
  std::mt19937_64 rng(3);
  const std::vector<sim::Disc> discs = {{{20.2, 20.6}, 6}, {{60.4, 20.1}, 6}, {{40, 50}, 6}, {{1.2, 50}, 6}};
  const GreyImage image = GreyImageFromImage8(sim::RenderDiscs(80, 64, discs, {}, rng));
  GreyImage mask(80, 64, 8, 0);
  for (int y = 14; y <= 27; ++y)
    for (int x = 14; x <= 27; ++x) mask.At(x, y) = 255;  // Covers the first disc: a fixed reflection.
  for (int y = 10; y <= 30; ++y)
    for (int x = 61; x <= 70; ++x) mask.At(x, y) = 255;  // Covers the right half of the second.
  BlobDetectionCounts counts;
  const std::vector<DetectedBlob> blobs = DetectBlobs(image, {}, &mask, &counts);
  ASSERT_EQ(blobs.size(), 3u);
  EXPECT_EQ(Nearest(blobs, discs[0].centre_px, 3), nullptr);
  const DetectedBlob* cut = Nearest(blobs, discs[1].centre_px, 3);
  ASSERT_NE(cut, nullptr);
  EXPECT_TRUE(cut->partly_hidden);
  const DetectedBlob* whole = Nearest(blobs, discs[2].centre_px, 0.2);
  ASSERT_NE(whole, nullptr);
  EXPECT_FALSE(whole->partly_hidden);
  const DetectedBlob* border = Nearest(blobs, discs[3].centre_px, 3);
  ASSERT_NE(border, nullptr);
  EXPECT_TRUE(border->partly_hidden);
  EXPECT_EQ(counts.partly_hidden, 2);
}

TEST(BlobDetection, RejectsNoiseSpecksAndStreaks) {
  GreyImage image(60, 40, 8, 10);
  image.At(5, 5) = 200;                                 // One hot pixel: below min_area_px.
  for (int x = 10; x < 50; ++x) image.At(x, 30) = 200;  // A one-pixel line: axis ratio 0.
  BlobDetectionCounts counts;
  EXPECT_TRUE(DetectBlobs(image, {}, nullptr, &counts).empty());
  EXPECT_EQ(counts.rejected_size, 1);
  EXPECT_EQ(counts.rejected_shape, 1);
}

TEST(BlobDetection, FixedThresholdIsUsed) {
  GreyImage image(20, 20, 8, 10);
  for (int y = 8; y < 11; ++y)
    for (int x = 8; x < 11; ++x) image.At(x, y) = 100;
  BlobDetectionOptions options;
  options.threshold = 120;
  EXPECT_TRUE(DetectBlobs(image, options).empty());
  options.threshold = 50;
  const std::vector<DetectedBlob> blobs = DetectBlobs(image, options);
  ASSERT_EQ(blobs.size(), 1u);
  EXPECT_NEAR(blobs[0].centre_px.x(), 9, 1e-12);
  EXPECT_NEAR(blobs[0].centre_px.y(), 9, 1e-12);
  EXPECT_EQ(blobs[0].area_px, 9);
}

TEST(BlobDetection, RejectsBadInput) {
  BlobDetectionOptions bad;
  bad.min_area_px = 0;
  EXPECT_THROW(DetectBlobs(GreyImage(4, 4), bad), std::invalid_argument);
  const GreyImage mask(5, 4);
  EXPECT_THROW(DetectBlobs(GreyImage(4, 4), {}, &mask), std::invalid_argument);
  GreyImage wrong(4, 4);
  wrong.values.pop_back();
  EXPECT_THROW(DetectBlobs(wrong, {}), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
