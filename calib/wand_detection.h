// calib/wand_detection.h — the calibration wand in the unlabelled blobs of one camera image, and in every
// camera frame of a wand take.
//
// The wand carries three collinear markers at distances marker_positions_m = (0, a, b) from its first marker,
// with a != b / 2, so its ends can be told apart. In an image the wand is three blobs (e0, m, e2) with m
// within a line tolerance of the segment e0-e2 and |e0 m| / |e0 e2| close to a / b. Perspective changes that
// ratio a little when the wand points towards the camera (0.40 becomes 0.43 for a 0.5 m wand at 3 m tilted
// 45 degrees in depth), hence the tolerance. An image where no triple qualifies (a marker hidden or merged)
// is "not found"; one where more than one qualifies (a ghost or reflection on the wand's line) is
// "ambiguous": both are skipped and counted.
#pragma once

#include <array>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/observation.h"

namespace mocap {

struct WandGeometry {
  std::vector<double> marker_positions_m = {0.0, 0.2,
                                            0.5};  // Along the wand from its first marker; 3 of them.

  double LengthM() const { return marker_positions_m.back() - marker_positions_m.front(); }
  double MiddleRatio() const;  // (p1 - p0) / (p2 - p0).
  // Throws std::invalid_argument unless there are three strictly increasing finite positions and the middle
  // one is not within 10% of the wand's centre (the ends must be distinguishable).
  void Check() const;
};

struct WandDetectionOptions {
  double max_line_distance_px = 2.0;          // The middle blob's distance from the end-to-end line, plus
  double max_line_distance_fraction = 0.015;  // this fraction of the end-to-end length in the image.
  double max_ratio_error = 0.08;              // |(|e0 m| / |e0 e2|) - MiddleRatio()|.
  double min_length_px = 15;                  // A shorter wand image is too uncertain to use.
  int max_blobs = 40;                         // Camera images with more blobs are skipped as ambiguous.
  void Check() const;                         // Throws std::invalid_argument naming the bad field.
};

enum class WandImageStatus { kFound, kNotFound, kAmbiguous };

struct WandInImage {
  WandImageStatus status = WandImageStatus::kNotFound;
  std::array<int, 3> blobs{-1, -1, -1};  // Indices into the blobs of markers 0, 1, 2 when found.
};

WandInImage FindWandInImage(std::span<const Eigen::Vector2d> blobs_px, const WandGeometry& wand,
                            const WandDetectionOptions& options);

// The wand seen by one camera in one frame: pixels (raw, distorted) of markers 0, 1, 2.
struct WandSighting {
  int frame = 0;
  int camera = 0;  // Index into the take's cameras.
  std::array<Eigen::Vector2d, 3> pixels_px;
};

struct WandSightings {
  std::vector<WandSighting> sightings;  // Sorted by (frame, camera).
  // Per take camera: camera frames where the wand was found, not found (with at least one blob), ambiguous.
  std::vector<int> found, not_found, ambiguous;
};

WandSightings DetectWand(const Take& take, const WandGeometry& wand, const WandDetectionOptions& options);

}  // namespace mocap
