// reconstruct/blob_detection.h — bright marker blobs in one grey image: sub-pixel centres, sizes and flags.
//
// Method, per image:
//  1. Background and noise from the image's own statistics: the median grey level (most pixels are dark)
//     and 1.4826 x the median absolute deviation (the noise's standard deviation for Gaussian noise).
//  2. Threshold: a fixed grey level, or automatically background + max(threshold_sigmas x noise,
//     min_contrast x full scale). Masked pixels (a static mask, non-zero = off) never pass.
//  3. Connected components (8-connected, OpenCV) of the pixels above the threshold.
//  4. Per component, over a window of the component's bounding box grown by centroid_margin_px (pixels of
//     other components and masked pixels excluded): the intensity-weighted centroid with the background
//     subtracted, weights I - background kept signed. Keeping the faint edge below the threshold and the
//     signed noise around it makes the centroid unbiased for a symmetric spot: a threshold cut alone would
//     pull the centre towards the pixel grid.
//  5. Size: the equivalent-area diameter 2 sqrt(A / pi) of A = sum(I - background) / (peak - background),
//     the spot's area at its peak level; for a disc with a soft edge this is the area inside the half-level
//     contour (plus pi^3 w^2 / 12 px^2 for a tanh edge of width w, sim/image_rendering.h). The peak level is
//     shared by the image's blobs (markers saturate or reflect alike): the median of their brightest pixels.
//  6. Shape: axis_ratio = sqrt(minor / major eigenvalue) of the intensity-weighted second moments of the
//     component's pixels (1 for a disc, 0.71 for two touching equal discs half a diameter apart). A
//     component below min_area_px or above max_area_px, or with an axis ratio below min_axis_ratio, is
//     rejected (counted, not reported).
//  7. Flags: merged when the axis ratio is below merged_axis_ratio (two overlapping spots make an elongated
//     blob) or, with merged_area_ratio > 0 and at least 3 blobs, when its area exceeds merged_area_ratio x
//     the median area of the image's blobs; partly hidden when it touches the image border or a masked
//     pixel within centroid_margin_px of its bounding box (its centre is then biased towards the visible part).
//
// Two maxima are not searched: marker spots are flat-topped (saturated), so their maxima are noise.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "reconstruct/grey_image.h"

namespace mocap {

struct BlobDetectionOptions {
  // A fixed threshold, in the image's grey levels (a pixel passes when its value is above it); unset: the
  // automatic threshold of step 2.
  std::optional<double> threshold;
  double threshold_sigmas = 6;     // Automatic threshold: noise multiples above the background.
  double min_contrast = 0.04;      // Automatic threshold: at least this share of full scale above background.
  double min_area_px = 2;          // Components with fewer pixels above the threshold are rejected (noise).
  double max_area_px = 5000;       // Larger components are rejected (a lamp, a window).
  double min_axis_ratio = 0.25;    // Rejected below this (a streak, an edge), see step 6.
  double merged_axis_ratio = 0.8;  // Flagged merged below this.
  double merged_area_ratio = 0;    // Flagged merged above this x the median area; 0 = off (see step 7).
  int centroid_margin_px = 2;      // Window margin around a component for the centroid and the size.
  void Check() const;              // Throws std::invalid_argument naming the bad field.
};

struct DetectedBlob {
  Eigen::Vector2d centre_px{0, 0};  // Intensity-weighted centroid, pixel centres on integers.
  double diameter_px = 0;           // Equivalent-area diameter at the peak level, step 5.
  int area_px = 0;                  // Pixels above the threshold.
  double axis_ratio = 1;            // Minor over major axis, (0, 1], step 6.
  double peak = 0;                  // Brightest pixel, grey levels.
  bool merged = false;              // Probably two or more spots, step 7.
  bool partly_hidden = false;       // Cut by the image border or the mask, step 7.
};

// What an image's components became.
struct BlobDetectionCounts {
  int found = 0;           // Reported blobs.
  int merged = 0;          // Of them flagged merged.
  int partly_hidden = 0;   // Of them flagged partly hidden.
  int rejected_size = 0;   // Components outside [min_area_px, max_area_px].
  int rejected_shape = 0;  // Components below min_axis_ratio.
  double threshold = 0;    // The grey level used.
  double background = 0;   // Estimated background level.
  double noise = 0;        // Estimated noise standard deviation, grey levels.
  BlobDetectionCounts& operator+=(const BlobDetectionCounts& other);  // Adds the counts (not the levels).
};

// Blobs of one image in row-major order of their first pixel. `mask`, when given, has the image's size; its
// non-zero pixels are off. Throws std::invalid_argument for bad options, an invalid image or a mask of
// another size. `counts`, when given, receives what became of the components.
std::vector<DetectedBlob> DetectBlobs(const GreyImage& image, const BlobDetectionOptions& options,
                                      const GreyImage* mask = nullptr, BlobDetectionCounts* counts = nullptr);

}  // namespace mocap
