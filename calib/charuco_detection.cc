#include "calib/charuco_detection.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include <opencv2/aruco.hpp>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace mocap {
namespace {

// OpenCV's predefined dictionaries by name, with their number of markers.
struct CharucoDictionary {
  cv::aruco::PREDEFINED_DICTIONARY_NAME id;
  int num_markers;
};

const std::map<std::string, CharucoDictionary>& Dictionaries() {
  using namespace cv::aruco;
  static const std::map<std::string, CharucoDictionary> names = {
      {"4X4_50", {DICT_4X4_50, 50}},
      {"4X4_100", {DICT_4X4_100, 100}},
      {"4X4_250", {DICT_4X4_250, 250}},
      {"4X4_1000", {DICT_4X4_1000, 1000}},
      {"5X5_50", {DICT_5X5_50, 50}},
      {"5X5_100", {DICT_5X5_100, 100}},
      {"5X5_250", {DICT_5X5_250, 250}},
      {"5X5_1000", {DICT_5X5_1000, 1000}},
      {"6X6_50", {DICT_6X6_50, 50}},
      {"6X6_100", {DICT_6X6_100, 100}},
      {"6X6_250", {DICT_6X6_250, 250}},
      {"6X6_1000", {DICT_6X6_1000, 1000}},
      {"7X7_50", {DICT_7X7_50, 50}},
      {"7X7_100", {DICT_7X7_100, 100}},
      {"7X7_250", {DICT_7X7_250, 250}},
      {"7X7_1000", {DICT_7X7_1000, 1000}},
      {"ARUCO_ORIGINAL", {DICT_ARUCO_ORIGINAL, 1024}}};
  return names;
}

// "dict_4x4_50", "4X4_50" -> "4X4_50".
std::string DictionaryKey(std::string name) {
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::toupper(c); });
  return name.rfind("DICT_", 0) == 0 ? name.substr(5) : name;
}

cv::Ptr<cv::aruco::CharucoBoard> Board(const CharucoPattern& pattern) {
  pattern.Check();
  return cv::aruco::CharucoBoard::create(
      pattern.squares_x, pattern.squares_y, static_cast<float>(pattern.square_m),
      static_cast<float>(pattern.marker_m),
      cv::aruco::getPredefinedDictionary(Dictionaries().at(DictionaryKey(pattern.dictionary)).id));
}

}  // namespace

void CharucoPattern::Check() const {
  MOCAP_CHECK(squares_x >= 2 && squares_y >= 2 && (squares_x - 1) * (squares_y - 1) >= 4,
              "a ChArUco board needs at least 4 inner corners (3x3 squares)");
  MOCAP_CHECK(square_m > 0 && std::isfinite(square_m), "the square size must be positive");
  MOCAP_CHECK(marker_m > 0 && marker_m < square_m, "the marker size must be positive and under the square's");
  const auto d = Dictionaries().find(DictionaryKey(dictionary));
  MOCAP_CHECK(d != Dictionaries().end(), "unknown ArUco dictionary '" << dictionary
                                                                      << "' (DICT_4X4_50 ... DICT_7X7_1000, "
                                                                         "DICT_ARUCO_ORIGINAL)");
  const int white_squares = squares_x * squares_y / 2;
  MOCAP_CHECK(d->second.num_markers >= white_squares, dictionary << " has " << d->second.num_markers
                                                                 << " markers, the board needs "
                                                                 << white_squares);
}

CalibrationTarget CharucoPattern::Target() const {
  const cv::Ptr<cv::aruco::CharucoBoard> board = Board(*this);
  CalibrationTarget target;
  for (std::size_t id = 0; id < board->chessboardCorners.size(); ++id) {
    const cv::Point3f& p = board->chessboardCorners[id];
    target.points_in_target[static_cast<int>(id)] = {p.x, p.y, p.z};
  }
  return target;
}

void CharucoDetectionOptions::Check() const {
  MOCAP_CHECK(min_corners >= 4, "min_corners must be >= 4");
  MOCAP_CHECK(max_half_window_px >= 2, "max_half_window_px must be >= 2");
}

std::vector<std::pair<int, Eigen::Vector2d>> DetectCharucoCorners(const std::string& image_path,
                                                                  const CharucoPattern& pattern,
                                                                  const CharucoDetectionOptions& options,
                                                                  Eigen::Vector2i* image_size_px) {
  options.Check();
  const cv::Ptr<cv::aruco::CharucoBoard> board = Board(pattern);
  const cv::Mat grey = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
  if (grey.empty()) throw Error(image_path, "", "cannot be read as an image");
  if (image_size_px) *image_size_px = {grey.cols, grey.rows};
  std::vector<int> marker_ids;
  std::vector<std::vector<cv::Point2f>> marker_corners, rejected;
  const cv::Ptr<cv::aruco::DetectorParameters> parameters = cv::aruco::DetectorParameters::create();
  cv::aruco::detectMarkers(grey, board->dictionary, marker_corners, marker_ids, parameters, rejected);
  std::vector<std::pair<int, Eigen::Vector2d>> found;
  if (marker_ids.empty()) return found;
  cv::aruco::refineDetectedMarkers(grey, board, marker_corners, marker_ids, rejected);
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  cv::aruco::interpolateCornersCharuco(marker_corners, marker_ids, grey, board, corners, ids);
  if (static_cast<int>(ids.size()) < options.min_corners) return found;
  // interpolateCornersCharuco's own refinement (OpenCV 4.6) lands half a pixel off on both axes (measured on
  // rendered boards: +0.495 px where cornerSubPix alone finds the saddle), so each corner is refined again
  // from there with a half-window of a tenth of the distance to its nearest neighbour, which keeps the window
  // inside the corner's own four squares (a marker's border starts an eighth of a square from the corner).
  for (std::size_t i = 0; i < ids.size(); ++i) {
    double nearest_px = 1e9;
    for (std::size_t j = 0; j < ids.size(); ++j)
      if (j != i) nearest_px = std::min(nearest_px, static_cast<double>(cv::norm(corners[i] - corners[j])));
    const int half_window = std::clamp(static_cast<int>(0.1 * nearest_px), 2, options.max_half_window_px);
    std::vector<cv::Point2f> corner = {corners[i]};
    cv::cornerSubPix(grey, corner, cv::Size(half_window, half_window), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 1e-4));
    found.emplace_back(ids[i], Eigen::Vector2d(corner[0].x, corner[0].y));
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return found;
}

TargetImageDetections DetectCharucoBoards(const std::vector<CameraImages>& cameras,
                                          const CharucoPattern& pattern,
                                          const CharucoDetectionOptions& options) {
  pattern.Check();
  options.Check();
  return DetectTargetInImages(cameras, [&](const std::string& path, Eigen::Vector2i* size_px) {
    return DetectCharucoCorners(path, pattern, options, size_px);
  });
}

}  // namespace mocap
