// calib/charuco_detection.h — ChArUco board corners in images, as target observations
// (calib/target_observations.h) for calib/target_calibration.h, with OpenCV's aruco module (opencv_contrib).
//
// A ChArUco board: squares_x x squares_y squares of square_m metres, the first (top-left) one black, with an
// ArUco marker of marker_m metres in every white square, from one of OpenCV's predefined dictionaries
// (DICT_4X4_50, DICT_5X5_100, DICT_6X6_250, DICT_ARUCO_ORIGINAL, ...: anipose's and Pose2Sim's boards). Its
// points are the chessboard's inner corners, (squares_x - 1) x (squares_y - 1) of them, id = row *
// (squares_x - 1) + column, at ((column + 1) square_m, (row + 1) square_m, 0) in the board's frame (OpenCV's
// CharucoBoard::chessboardCorners).
// Unlike a chessboard, a board seen in part still gives the corners beside the markers found, each with its
// id: boards cut by the image border, seen at grazing angles or half hidden all count, which is what
// ChArUco boards are for.
// Detection: detectMarkers, refineDetectedMarkers against the board (markers missed at first), then
// interpolateCornersCharuco (each corner from the local homography of its neighbouring markers), then
// cornerSubPix from there (OpenCV 4.6's own refinement is half a pixel off). An image with fewer than
// min_corners corners gives none.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "calib/target_image_detection.h"
#include "calib/target_observations.h"

namespace mocap {

struct CharucoPattern {
  int squares_x = 5, squares_y = 7;
  double square_m = 0.04, marker_m = 0.03;
  std::string dictionary = "DICT_4X4_50";  // OpenCV's name; the "DICT_" prefix and the case are optional.
  CalibrationTarget Target() const;
  // Throws std::invalid_argument: fewer than 2 squares a side, a marker that is not smaller than its
  // square, an unknown dictionary, or one with fewer markers than the board's white squares.
  void Check() const;
};

struct CharucoDetectionOptions {
  int min_corners = 4;          // An image with fewer corners gives none (four off one line fix a view).
  int max_half_window_px = 10;  // Of the final cornerSubPix (a tenth of the corner spacing, at most this).
  void Check() const;           // Throws std::invalid_argument naming the bad field.
};

// The corners found in one grey or colour image file, (id, pixel) in id order; none when the board is not
// found. Throws mocap::Error naming the file when it cannot be read as an image. image_size_px, when given,
// receives the image's width and height.
std::vector<std::pair<int, Eigen::Vector2d>> DetectCharucoCorners(const std::string& image_path,
                                                                  const CharucoPattern& pattern,
                                                                  const CharucoDetectionOptions& options,
                                                                  Eigen::Vector2i* image_size_px = nullptr);

// Every camera's images (calib/target_image_detection.h).
TargetImageDetections DetectCharucoBoards(const std::vector<CameraImages>& cameras,
                                          const CharucoPattern& pattern,
                                          const CharucoDetectionOptions& options);

}  // namespace mocap
