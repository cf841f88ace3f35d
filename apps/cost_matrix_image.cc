#include "apps/cost_matrix_image.h"

#include <algorithm>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/io/file_util.h"
#include "similarity/joint_weights.h"

namespace mocap::apps {

void WriteCostMatrixPng(const std::string& path, const CostMatrix& cost, const DtwPath& path_cells) {
  const int rows = static_cast<int>(cost.rows()), cols = static_cast<int>(cost.cols());
  // Both commands reject empty motions before they compute a cost matrix.
  MOCAP_INTERNAL_CHECK(rows > 0 && cols > 0, "empty cost matrix");
  std::vector<double> values(cost.data(), cost.data() + cost.size());
  const std::size_t p99 = std::min(values.size() - 1, values.size() * 99 / 100);
  std::nth_element(values.begin(), values.begin() + p99, values.end());
  const double high = values[p99];
  const double low = cost.minCoeff();
  const double span = high > low ? high - low : 1;
  cv::Mat image(rows, cols, CV_8UC3);
  for (int i = 0; i < rows; ++i) {
    cv::Vec3b* row = image.ptr<cv::Vec3b>(rows - 1 - i);  // A's frame 0 at the bottom.
    for (int j = 0; j < cols; ++j) {
      const double t = std::clamp((cost(i, j) - low) / span, 0.0, 1.0);
      const double red = std::min(1.0, 2 * t), green = std::max(0.0, 2 * t - 1) * 0.9;
      row[j] = cv::Vec3b(0, static_cast<uchar>(255 * green), static_cast<uchar>(255 * red));  // BGR.
    }
  }
  const int larger = std::max(rows, cols);
  cv::Mat scaled = image;
  double scale = 1;
  if (larger < 512) {
    scale = std::min(8, (512 + larger - 1) / larger);
    cv::resize(image, scaled, cv::Size(), scale, scale, cv::INTER_NEAREST);
  } else if (larger > 4096) {
    scale = 4096.0 / larger;
    cv::resize(image, scaled, cv::Size(), scale, scale, cv::INTER_AREA);
  }
  for (const PathCell& cell : path_cells) {
    const int x = static_cast<int>(cell.b * scale), y = static_cast<int>((rows - 1 - cell.a) * scale);
    const int size = std::max(1, static_cast<int>(scale));
    cv::rectangle(scaled, cv::Rect(x, y, size, size), cv::Scalar(255, 255, 255), cv::FILLED);
  }
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", scaled, bytes)) throw Error(path, "", "could not encode the PNG");
  WriteFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

void CostCommandOptions::Add(CLI::App& app) {
  app.add_option("--cost", cost, "Local cost measure: quat (d^q) or points (d^p)")
      ->check(CLI::IsMember({"quat", "points"}))
      ->capture_default_str();
  app.add_option("--rho", rho, "d^p window radius in frames (window 2 rho + 1, edge frames repeated)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--weights", weights_file,
                 "Joint weights CSV (header joint,weight; unlisted joints weigh 1)");
  app.add_flag("--geodesic", geodesic,
               "d^q: geodesic variant (rotation angle / pi) instead of 1 - |<q, q'>|");
  app.add_flag("--include-root", include_root, "d^q: include the root's global orientation");
  app.add_option(
         "--points-normalization", points_normalization,
         "d^p value: sum (the article's weighted sum of squares, m^2), mean (divided by 2 rho + 1, m^2) "
         "or rms (square root of mean, m)")
      ->check(CLI::IsMember({"sum", "mean", "rms"}))
      ->capture_default_str();
}

CostOptions CostCommandOptions::Resolve(const std::vector<std::string>& joint_names) const {
  CostOptions options;
  options.measure = cost == "points" ? CostMeasure::kPoints : CostMeasure::kQuaternions;
  options.points.window_radius = rho;
  options.points.divide_by_window_size = points_normalization != "sum";
  options.points.square_root = points_normalization == "rms";
  options.quaternions.geodesic = geodesic;
  options.quaternions.include_root = include_root;
  if (!weights_file.empty()) options.joint_weights = ReadJointWeights(weights_file, joint_names);
  return options;
}

}  // namespace mocap::apps
