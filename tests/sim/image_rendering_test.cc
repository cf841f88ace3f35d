#include "sim/image_rendering.h"

#include <gtest/gtest.h>

#include "sim/random.h"

namespace mocap::sim {
namespace {

TEST(ImageRendering, DiscCentroidIsTheBlobCentre) {
  auto rng = StreamRng(1, "img");
  ImageRenderOptions options;
  options.sensor_noise = 0;
  const Disc disc{{40.3, 25.8}, 6.0};
  const Image8 image = RenderDiscs(80, 50, {disc}, options, rng);
  double sx = 0, sy = 0, sw = 0;
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const double w = std::max(0.0, image.At(x, y) - options.background - 1);
      sx += w * x, sy += w * y, sw += w;
    }
  }
  // Rounding to 8 bits and the discrete grid bias the centroid by a few hundredths of a pixel at most.
  constexpr double kMaxCentroidErrorPx = 0.05;
  EXPECT_NEAR(sx / sw, disc.centre_px.x(), kMaxCentroidErrorPx);
  EXPECT_NEAR(sy / sw, disc.centre_px.y(), kMaxCentroidErrorPx);
  EXPECT_GE(image.At(40, 26), 200);
  EXPECT_EQ(image.At(0, 0), 12);
}

TEST(ImageRendering, SensorNoiseHasTheConfiguredSpread) {
  auto rng = StreamRng(2, "img");
  ImageRenderOptions options;
  options.background = 50;
  options.sensor_noise = 3;
  const Image8 image = RenderDiscs(200, 100, {}, options, rng);
  double s = 0, s2 = 0;
  for (auto v : image.pixels) s += v, s2 += double(v) * v;
  const double n = image.pixels.size();
  const double mean = s / n, std = std::sqrt(s2 / n - mean * mean);
  EXPECT_NEAR(mean, 50, 0.1);
  EXPECT_NEAR(std, std::sqrt(9 + 1.0 / 12), 0.1);  // Rounding adds 1/12 of a grey level squared.
}

}  // namespace
}  // namespace mocap::sim
