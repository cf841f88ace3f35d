#include "sim/image_rendering.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "sim/random.h"

namespace mocap::sim {

void ImageRenderOptions::Check() const {
  MOCAP_CHECK(background >= 0 && peak <= 255 && background < peak, "need 0 <= background < peak <= 255");
  MOCAP_CHECK(sensor_noise >= 0 && edge_px > 0, "sensor_noise must be >= 0 and edge_px > 0");
  MOCAP_CHECK(ghost_diameter_min_px > 0 && ghost_diameter_min_px <= ghost_diameter_max_px,
              "ghost diameters need 0 < min <= max");
}

Image8 RenderDiscs(int width_px, int height_px, const std::vector<Disc>& discs,
                   const ImageRenderOptions& options, std::mt19937_64& rng) {
  options.Check();
  MOCAP_CHECK(width_px > 0 && height_px > 0, "image size must be positive");
  std::vector<float> level(static_cast<std::size_t>(width_px) * height_px,
                           static_cast<float>(options.background));
  const double amplitude = options.peak - options.background;
  for (const Disc& d : discs) {
    const double radius = 0.5 * d.diameter_px;
    const double reach = radius + 4 * options.edge_px;
    const int x0 = std::max(0, static_cast<int>(std::floor(d.centre_px.x() - reach)));
    const int x1 = std::min(width_px - 1, static_cast<int>(std::ceil(d.centre_px.x() + reach)));
    const int y0 = std::max(0, static_cast<int>(std::floor(d.centre_px.y() - reach)));
    const int y1 = std::min(height_px - 1, static_cast<int>(std::ceil(d.centre_px.y() + reach)));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const double r = std::hypot(x - d.centre_px.x(), y - d.centre_px.y());
        const double v = amplitude * 0.5 * (1 - std::tanh((r - radius) / options.edge_px));
        float& p = level[static_cast<std::size_t>(y) * width_px + x];
        p = std::max(p, static_cast<float>(options.background + v));
      }
    }
  }
  Image8 image(width_px, height_px);
  for (std::size_t i = 0; i < level.size(); ++i) {
    const double v = level[i] + Gaussian(rng, options.sensor_noise);
    image.pixels[i] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
  }
  return image;
}

}  // namespace mocap::sim
