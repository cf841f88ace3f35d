// calib/target_image_detection.h — a calibration target's points found in every camera's images, as target
// observations (calib/target_observations.h): the loop over cameras and images that chessboard and ChArUco
// detection (calib/chessboard_detection.h, calib/charuco_detection.h) share.
#pragma once

#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "calib/target_observations.h"

namespace mocap {

struct CameraImages {
  std::string camera;  // Name.
  std::vector<std::string>
      images;  // The frame of an image is its index: images of one index are simultaneous.
};

struct TargetImageDetections {
  TargetObservations observations;             // Frame = image index; cameras in the order given.
  std::vector<Eigen::Vector2i> image_size_px;  // Per camera.
  std::vector<int> found, not_found;           // Images per camera.
  std::vector<std::string> images_not_found;   // Paths of images without the target.
};

// The target's points in one image file, (point id, pixel), none when it is not found; sets *size_px to the
// image's width and height; throws mocap::Error naming the file when it cannot be read as an image.
using ImageTargetDetector = std::function<std::vector<std::pair<int, Eigen::Vector2d>>(
    const std::string& path, Eigen::Vector2i* size_px)>;

// Runs detect on every image of every camera. Throws mocap::Error when an image cannot be read or a camera's
// images differ in size.
TargetImageDetections DetectTargetInImages(const std::vector<CameraImages>& cameras,
                                           const ImageTargetDetector& detect);

}  // namespace mocap
