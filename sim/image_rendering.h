// sim/image_rendering.h — synthetic camera images for the blob-detection path: dark background with sensor
// noise and bright, anti-aliased discs at the blobs of a camera frame.
//
// A disc of diameter D centred on c has intensity
//   I(p) = background + (peak - background) * 0.5 * (1 - tanh((|p - c| - D / 2) / edge_px)),
// plus N(0, sensor_noise^2) on every pixel, rounded and clamped to [0, 255]. Marker blobs are rendered with
// the diameter that follows distance and optics (fx * marker diameter / depth, see observation_synthesis.h);
// ghosts and reflections — the bright non-marker spots — with a diameter drawn uniformly from
// ghost_diameter_px.
#pragma once

#include <random>
#include <vector>

#include <Eigen/Core>

#include "core/image.h"

namespace mocap::sim {

struct ImageRenderOptions {
  double background = 12;
  double peak = 235;
  double sensor_noise = 2.0;  // Standard deviation, grey levels.
  double edge_px = 0.5;       // Width of the disc's edge.
  double ghost_diameter_min_px = 3, ghost_diameter_max_px = 8;
  void Check() const;
};

struct Disc {
  Eigen::Vector2d centre_px{0, 0};
  double diameter_px = 2;
};

Image8 RenderDiscs(int width_px, int height_px, const std::vector<Disc>& discs,
                   const ImageRenderOptions& options, std::mt19937_64& rng);

}  // namespace mocap::sim
