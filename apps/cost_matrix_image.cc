#include "apps/cost_matrix_image.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <utility>
#include <vector>

#include "apps/exit_status.h"
#include "apps/memory_budget.h"
#include "core/error.h"
#include "similarity/joint_weights.h"

namespace mocap::apps {

int CostFigureSize::MaxCells() const {
  return std::max(1, kMaxCostImageCells * std::max(width_px, height_px) / kCostFigureWidthPx);
}

CostFigureSize ParseCostFigureSize(const std::string& text, const std::string& option) {
  CostFigureSize size;
  char x = 0, extra = 0;
  std::istringstream in(text);
  if (!(in >> size.width_px >> x >> size.height_px) || (x != 'x' && x != 'X') || (in >> extra) ||
      size.width_px < 200 || size.width_px > 8000 || size.height_px < 200 || size.height_px > 8000) {
    throw UsageError(option + ": expected WxH in pixels, each 200-8000 (e.g. 1000x900), got '" + text + "'");
  }
  return size;
}

namespace {

std::string AxisTitle(const char* which, const std::string& name, int frames, double rate_hz) {
  std::ostringstream title;
  title << which << ": " << name << " (frame";
  if (rate_hz > 0)
    title << "; " << rate_hz << " Hz, " << std::fixed << std::setprecision(1) << frames / rate_hz << " s";
  title << ")";
  return title.str();
}

}  // namespace

PlotFigure CostMatrixFigure(const PooledCostMatrix& pooled, const DtwPath& path_cells,
                            const CostFigureLabels& labels, const CostFigureSize& size) {
  const int rows = pooled.source_rows, cols = pooled.source_cols;
  // Both commands reject empty motions before they compute a cost matrix.
  MOCAP_INTERNAL_CHECK(rows > 0 && cols > 0 && !pooled.values.empty(), "empty cost matrix");
  PlotImage image;
  {
    image.rows = pooled.rows;
    image.cols = pooled.cols;
    // A pooled cell covers factor frames; the last may reach past the matrix, and the window clips it.
    image.x_min = image.y_min = -0.5;
    image.x_max = pooled.cols * pooled.factor - 0.5;
    image.y_max = pooled.rows * pooled.factor - 0.5;
    std::vector<double> sorted;
    sorted.reserve(pooled.values.size());
    for (double v : pooled.values)
      if (!std::isnan(v)) sorted.push_back(v);
    if (sorted.empty()) sorted.push_back(0);
    const std::size_t p99 = std::min(sorted.size() - 1, sorted.size() * 99 / 100);
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(p99), sorted.end());
    image.value_max = sorted[p99];
    image.value_min = *std::min_element(sorted.begin(), sorted.end());
    if (!(image.value_max > image.value_min)) image.value_max = image.value_min + 1;  // A constant matrix.
    image.values = pooled.values;
    image.colour_map = HeatColourMap();
    image.colour_bar_label = labels.cost_label.empty() ? "cost" : labels.cost_label;
    if (pooled.factor > 1) {
      const std::string f = std::to_string(pooled.factor);
      image.colour_bar_label +=
          std::string(", ") + CostPoolingName(pooled.pooling) + " of " + f + " x " + f + " cells";
    }
  }
  PlotPanel panel;
  panel.title =
      labels.title.empty() ? "Cost matrix, A = " + labels.a_name + ", B = " + labels.b_name : labels.title;
  panel.x_label = AxisTitle("B", labels.b_name, cols, labels.b_rate_hz);
  panel.y_label = AxisTitle("A", labels.a_name, rows, labels.a_rate_hz);
  panel.x_min = -0.5;
  panel.x_max = cols - 0.5;
  panel.y_min = -0.5;
  panel.y_max = rows - 0.5;
  panel.images.push_back(std::move(image));
  if (!path_cells.empty()) {
    PlotLine line;
    line.colour = {255, 255, 255};
    line.width = 2;
    for (const PathCell& cell : path_cells) {
      line.x.push_back(cell.b);
      line.y.push_back(cell.a);
    }
    if (line.x.size() == 1) {  // One cell: a point-sized line so that it shows.
      line.x.push_back(line.x.front());
      line.y.push_back(line.y.front());
    }
    panel.lines.push_back(std::move(line));
  }
  PlotFigure figure;
  figure.width_px = size.width_px;
  figure.height_px = size.height_px;
  figure.panels.push_back(std::move(panel));
  return figure;
}

PlotFigure CostMatrixFigure(const CostMatrix& cost, const DtwPath& path_cells, const CostFigureLabels& labels,
                            const CostFigureSize& size) {
  return CostMatrixFigure(PoolCostMatrix(cost, size.MaxCells(), CostPooling::kMean), path_cells, labels,
                          size);
}

void WriteCostMatrixPng(const std::filesystem::path& path, const PooledCostMatrix& pooled,
                        const DtwPath& path_cells, const CostFigureLabels& labels,
                        const CostFigureSize& size) {
  WritePlotPng(path, CostMatrixFigure(pooled, path_cells, labels, size));
}

void WriteCostMatrixPng(const std::filesystem::path& path, const CostMatrix& cost, const DtwPath& path_cells,
                        const CostFigureLabels& labels, const CostFigureSize& size) {
  WritePlotPng(path, CostMatrixFigure(cost, path_cells, labels, size));
}

std::string TakeName(const std::filesystem::path& motion_path) {
  const std::string stem = motion_path.stem().string();
  const bool stage_file = stem == "motion" || stem == "warped" || stem == "angles" || stem == "markers";
  if (stage_file && motion_path.has_parent_path()) {
    const std::filesystem::path take = motion_path.parent_path().parent_path();
    if (!take.filename().empty()) return take.filename().string();
  }
  return stem;
}

std::string CostLabel(const CostOptions& options) {
  if (options.measure == CostMeasure::kQuaternions)
    return options.quaternions.geodesic ? "d^q geodesic (rotation angle / pi, no unit)"
                                        : "d^q = 1 - |<q, q'>| (no unit)";
  if (options.points.square_root) return "d^p rms (m)";
  return options.points.divide_by_window_size ? "d^p mean (m^2)" : "d^p (m^2)";
}

void MatrixOutputOptions::Add(CLI::App& app, const std::string& figure_file) {
  app.add_option(
      "--max-memory", max_memory,
      "Memory budget, e.g. 2G (default: half the machine's memory); over it the matrix is not held");
  app.add_option("--image-size", image_size, figure_file + " size in pixels, WxH")->capture_default_str();
  app.add_option("--pooling", pooling,
                 "Large matrices in " + figure_file + ": mean or min of each block of cells")
      ->check(CLI::IsMember({"mean", "min"}))
      ->capture_default_str();
}

std::int64_t MatrixOutputOptions::BudgetBytes() const {
  return max_memory.empty() ? DefaultMemoryBudget() : ParseMemorySize(max_memory, "--max-memory");
}

CostFigureSize MatrixOutputOptions::FigureSize() const {
  return ParseCostFigureSize(image_size, "--image-size");
}

CostPooling MatrixOutputOptions::Pooling() const {
  return pooling == "min" ? CostPooling::kMin : CostPooling::kMean;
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
