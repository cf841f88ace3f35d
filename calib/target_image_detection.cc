#include "calib/target_image_detection.h"

#include "core/error.h"

namespace mocap {

TargetImageDetections DetectTargetInImages(const std::vector<CameraImages>& cameras,
                                           const ImageTargetDetector& detect) {
  TargetImageDetections d;
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    d.observations.cameras.push_back(cameras[k].camera);
    d.image_size_px.emplace_back(0, 0);
    d.found.push_back(0);
    d.not_found.push_back(0);
    for (std::size_t i = 0; i < cameras[k].images.size(); ++i) {
      const std::string& path = cameras[k].images[i];
      Eigen::Vector2i size(0, 0);
      const std::vector<std::pair<int, Eigen::Vector2d>> points = detect(path, &size);
      if (i == 0) {
        d.image_size_px[k] = size;
      } else if (size != d.image_size_px[k]) {
        throw Error(path, "",
                    "image size " + std::to_string(size.x()) + "x" + std::to_string(size.y()) +
                        " differs from the camera's first image (" + std::to_string(d.image_size_px[k].x()) +
                        "x" + std::to_string(d.image_size_px[k].y()) + ")");
      }
      if (points.empty()) {
        ++d.not_found[k];
        d.images_not_found.push_back(path);
        continue;
      }
      ++d.found[k];
      for (const auto& [id, pixel] : points)
        d.observations.observations.push_back({static_cast<int>(i), static_cast<int>(k), id, pixel});
    }
  }
  return d;
}

}  // namespace mocap
