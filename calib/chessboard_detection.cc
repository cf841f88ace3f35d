#include "calib/chessboard_detection.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace mocap {

CalibrationTarget ChessboardPattern::Target() const {
  Check();
  CalibrationTarget target;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < columns; ++c)
      target.points_in_target[r * columns + c] = {c * square_m, r * square_m, 0};
  return target;
}

void ChessboardPattern::Check() const {
  MOCAP_CHECK(columns >= 2 && rows >= 2, "a chessboard needs at least 2x2 inner corners");
  MOCAP_CHECK(square_m > 0 && std::isfinite(square_m), "the square size must be positive");
}

void ChessboardDetectionOptions::Check() const {
  MOCAP_CHECK(subpixel_half_window_px >= 1, "subpixel_half_window_px must be >= 1");
  MOCAP_CHECK(subpixel_max_iterations >= 1, "subpixel_max_iterations must be >= 1");
  MOCAP_CHECK(subpixel_epsilon_px > 0, "subpixel_epsilon_px must be positive");
}

std::optional<std::vector<Eigen::Vector2d>> DetectChessboardCorners(const std::string& image_path,
                                                                    const ChessboardPattern& pattern,
                                                                    const ChessboardDetectionOptions& options,
                                                                    Eigen::Vector2i* image_size_px) {
  pattern.Check();
  options.Check();
  const cv::Mat grey = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
  if (grey.empty()) throw Error(image_path, "", "cannot be read as an image");
  if (image_size_px) *image_size_px = {grey.cols, grey.rows};
  std::vector<cv::Point2f> corners;
  const cv::Size size(pattern.columns, pattern.rows);
  if (!cv::findChessboardCorners(
          grey, size, corners,
          cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_FAST_CHECK))
    return std::nullopt;
  const int h = options.subpixel_half_window_px;
  cv::cornerSubPix(grey, corners, cv::Size(h, h), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT,
                                    options.subpixel_max_iterations, options.subpixel_epsilon_px));
  std::vector<Eigen::Vector2d> result;
  for (const cv::Point2f& p : corners) result.emplace_back(p.x, p.y);
  return result;
}

ChessboardDetections DetectChessboards(const std::vector<ChessboardCameraImages>& cameras,
                                       const ChessboardPattern& pattern,
                                       const ChessboardDetectionOptions& options) {
  ChessboardDetections d;
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    d.observations.cameras.push_back(cameras[k].camera);
    d.image_size_px.emplace_back(0, 0);
    d.found.push_back(0);
    d.not_found.push_back(0);
    for (std::size_t i = 0; i < cameras[k].images.size(); ++i) {
      const std::string& path = cameras[k].images[i];
      Eigen::Vector2i size;
      const auto corners = DetectChessboardCorners(path, pattern, options, &size);
      if (i == 0) {
        d.image_size_px[k] = size;
      } else if (size != d.image_size_px[k]) {
        throw Error(path, "",
                    "image size " + std::to_string(size.x()) + "x" + std::to_string(size.y()) +
                        " differs from the camera's first image (" + std::to_string(d.image_size_px[k].x()) +
                        "x" + std::to_string(d.image_size_px[k].y()) + ")");
      }
      if (!corners) {
        ++d.not_found[k];
        d.images_not_found.push_back(path);
        continue;
      }
      ++d.found[k];
      for (std::size_t c = 0; c < corners->size(); ++c)
        d.observations.observations.push_back(
            {static_cast<int>(i), static_cast<int>(k), static_cast<int>(c), (*corners)[c]});
    }
  }
  return d;
}

}  // namespace mocap
