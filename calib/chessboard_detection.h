// calib/chessboard_detection.h — chessboard corners in images, as target observations
// (calib/target_observations.h) for calib/target_calibration.h.
//
// A chessboard of `columns` x `rows` inner corners (OpenCV's pattern size: 9x6 for a board of 10x7
// squares) with squares of square_m metres. Point ids run row by row in OpenCV's corner order,
// id = row * columns + column, at (column * square_m, row * square_m, 0) in the board's frame.
// Detection: OpenCV findChessboardCorners (adaptive threshold, image normalisation, fast check), then
// cornerSubPix on the grey image. A board seen partly or not at all gives no corners for that image (the
// detector needs every inner corner); OpenCV orders the corners of a board that is not square consistently
// up to a half turn, which cameras seeing the same side of the board share.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "calib/target_image_detection.h"
#include "calib/target_observations.h"

namespace mocap {

struct ChessboardPattern {
  int columns = 9, rows = 6;  // Inner corners.
  double square_m = 0.025;
  CalibrationTarget Target() const;
  void Check() const;  // Throws std::invalid_argument: fewer than 2 corners a side, a square that is not
                       // positive.
};

struct ChessboardDetectionOptions {
  int subpixel_half_window_px = 11;  // cornerSubPix winSize: a (2 h + 1)^2 window (OpenCV samples pass 11).
  int subpixel_max_iterations = 30;
  double subpixel_epsilon_px = 1e-4;
  void Check() const;  // Throws std::invalid_argument naming the bad field.
};

// The corners of one grey or colour image file, in point-id order; std::nullopt when the board is not
// found. Throws mocap::Error naming the file when it cannot be read as an image. image_size_px, when given,
// receives the image's width and height.
std::optional<std::vector<Eigen::Vector2d>> DetectChessboardCorners(const std::string& image_path,
                                                                    const ChessboardPattern& pattern,
                                                                    const ChessboardDetectionOptions& options,
                                                                    Eigen::Vector2i* image_size_px = nullptr);

// Every camera's images (calib/target_image_detection.h); point ids as above.
TargetImageDetections DetectChessboards(const std::vector<CameraImages>& cameras,
                                        const ChessboardPattern& pattern,
                                        const ChessboardDetectionOptions& options);

}  // namespace mocap
