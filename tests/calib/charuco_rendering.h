// tests/calib/charuco_rendering.h — views of a ChArUco board whose pose is known, for the detection and
// command tests: OpenCV's drawing of the board (200 px per square) warped into a 960 x 720 pinhole camera at
// 4 x 4 samples per pixel, averaged down and given sensor noise, so that every corner's true pixel is its
// projection. Independent of the code under test but for the CharucoPattern struct.
#pragma once

#include <cmath>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "calib/charuco_detection.h"
#include "core/camera.h"
#include "core/rigid3.h"

namespace mocap::testing {

namespace fs = std::filesystem;

constexpr int kWidthPx = 960, kHeightPx = 720;
constexpr int kBoardPxPerSquare = 200, kBoardMarginPx = 40;
constexpr double kNoiseGreyLevels = 3;

inline Camera TrueCamera() {
  Camera c;
  c.name = "cam1";
  c.width_px = kWidthPx;
  c.height_px = kHeightPx;
  c.fx_px() = 820;
  c.fy_px() = 821;
  c.cx_px() = 482.5;
  c.cy_px() = 357;
  return c;
}

struct RenderedView {
  std::string path;
  Rigid3d cam_from_board;
  std::map<int, Eigen::Vector2d> truth_px;  // Corners projecting inside the image, by id.
};

// Writes the view of the board at cam_from_board to dir/name.png.
inline RenderedView Render(const CharucoPattern& pattern, cv::aruco::PREDEFINED_DICTIONARY_NAME dictionary,
                           const Camera& camera, const Rigid3d& cam_from_board, const fs::path& dir,
                           const std::string& name, std::mt19937& rng) {
  const double px_per_m = kBoardPxPerSquare / pattern.square_m;
  const int board_w = pattern.squares_x * kBoardPxPerSquare + 2 * kBoardMarginPx;
  const int board_h = pattern.squares_y * kBoardPxPerSquare + 2 * kBoardMarginPx;
  // OpenCV's own drawing of the board (the printed board), the first square black at pixels [margin,
  // margin + 200): a point (x, y) of the board, metres, is at pixel margin - 0.5 + 200 (x, y) / square_m.
  cv::Mat board;
  cv::aruco::CharucoBoard::create(pattern.squares_x, pattern.squares_y, static_cast<float>(pattern.square_m),
                                  static_cast<float>(pattern.marker_m),
                                  cv::aruco::getPredefinedDictionary(dictionary))
      ->draw(cv::Size(board_w, board_h), board, kBoardMarginPx, 1);
  // Printed pixel -> board metres -> camera pixel (pinhole) -> 4x supersampled pixel.
  Eigen::Matrix3d metres_from_printed;
  metres_from_printed << 1 / px_per_m, 0, -(kBoardMarginPx - 0.5) / px_per_m, 0, 1 / px_per_m,
      -(kBoardMarginPx - 0.5) / px_per_m, 0, 0, 1;
  const Eigen::Matrix3d r = cam_from_board.rotation.toRotationMatrix();
  Eigen::Matrix3d plane;  // [r1 r2 t]: board (x, y, 1) -> camera (X, Y, Z).
  plane << r.col(0), r.col(1), cam_from_board.translation;
  Eigen::Matrix3d k;
  k << camera.fx_px(), 0, camera.cx_px(), 0, camera.fy_px(), camera.cy_px(), 0, 0, 1;
  Eigen::Matrix3d supersampled;
  supersampled << 4, 0, 1.5, 0, 4, 1.5, 0, 0, 1;
  const Eigen::Matrix3d h = supersampled * k * plane * metres_from_printed;
  cv::Mat h_cv(3, 3, CV_64F);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) h_cv.at<double>(i, j) = h(i, j);
  cv::Mat fine, image;
  cv::warpPerspective(board, fine, h_cv, cv::Size(4 * kWidthPx, 4 * kHeightPx), cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar(90));
  cv::resize(fine, image, cv::Size(kWidthPx, kHeightPx), 0, 0, cv::INTER_AREA);
  std::normal_distribution<double> noise(0, kNoiseGreyLevels);
  for (int v = 0; v < image.rows; ++v)
    for (int u = 0; u < image.cols; ++u)
      image.at<unsigned char>(v, u) =
          cv::saturate_cast<unsigned char>(image.at<unsigned char>(v, u) + noise(rng));
  RenderedView view{(dir / (name + ".png")).string(), cam_from_board, {}};
  cv::imwrite(view.path, image);
  for (int id = 0; id < (pattern.squares_x - 1) * (pattern.squares_y - 1); ++id) {
    const int column = id % (pattern.squares_x - 1), row = id / (pattern.squares_x - 1);
    const Eigen::Vector3d in_cam =
        cam_from_board * Eigen::Vector3d((column + 1) * pattern.square_m, (row + 1) * pattern.square_m, 0);
    const Eigen::Vector2d px(camera.fx_px() * in_cam.x() / in_cam.z() + camera.cx_px(),
                             camera.fy_px() * in_cam.y() / in_cam.z() + camera.cy_px());
    if (px.x() > 0 && px.y() > 0 && px.x() < kWidthPx - 1 && px.y() < kHeightPx - 1) view.truth_px[id] = px;
  }
  return view;
}

// The board's centre `distance_m` ahead, shifted by (dx, dy) metres and tilted.
inline Rigid3d BoardPose(const CharucoPattern& pattern, double distance_m, double dx, double dy,
                         double tilt_x, double tilt_y, double turn) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(tilt_x, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(tilt_y, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d centre_in_board(0.5 * pattern.squares_x * pattern.square_m,
                                        0.5 * pattern.squares_y * pattern.square_m, 0);
  return Rigid3d(q, Eigen::Vector3d(dx, dy, distance_m) - q * centre_in_board);
}

// count views of the default board (5x7 squares of 40 mm, DICT_4X4_50) in front of TrueCamera() at 0.5-0.9 m,
// tilted by up to 34 degrees; every fourth one cut by the image's border.
inline std::vector<RenderedView> RenderViews(const fs::path& dir, int count) {
  const CharucoPattern pattern;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<RenderedView> views;
  for (int i = 0; i < count; ++i) {
    // Every fourth view is cut by the image's border: its centre at the left or right edge of the image.
    const double distance_m = 0.7 + 0.2 * u(rng);
    const double edge_m = distance_m * 0.5 * kWidthPx / TrueCamera().fx_px();
    const double dx = i % 4 != 3 ? 0.08 * u(rng) : i % 8 == 3 ? edge_m : -edge_m;
    views.push_back(
        Render(pattern, cv::aruco::DICT_4X4_50, TrueCamera(),
               BoardPose(pattern, distance_m, dx, 0.06 * u(rng), 0.6 * u(rng), 0.6 * u(rng), 0.4 * u(rng)),
               dir, "view" + std::to_string(i), rng));
  }
  return views;
}

}  // namespace mocap::testing
