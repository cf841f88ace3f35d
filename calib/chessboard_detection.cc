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

TargetImageDetections DetectChessboards(const std::vector<CameraImages>& cameras,
                                        const ChessboardPattern& pattern,
                                        const ChessboardDetectionOptions& options) {
  return DetectTargetInImages(cameras, [&](const std::string& path, Eigen::Vector2i* size_px) {
    std::vector<std::pair<int, Eigen::Vector2d>> points;
    const auto corners = DetectChessboardCorners(path, pattern, options, size_px);
    if (corners)
      for (std::size_t c = 0; c < corners->size(); ++c)
        points.emplace_back(static_cast<int>(c), (*corners)[c]);
    return points;
  });
}

}  // namespace mocap
