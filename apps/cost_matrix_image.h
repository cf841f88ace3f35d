// apps/cost_matrix_image.h — drawing cost matrices as the article does (its Figures 8 and 9), and the options
// that compare and selfsim share.
//
// The figure (apps/plot.h, PLplot): B's frames run along the horizontal axis (left to right), A's along the
// vertical axis from the bottom up, both in frames with tick labels, the axis titles naming the takes; cell
// (a, b) is centred on (x = b, y = a), so the window is [-0.5, N_B - 0.5] x [-0.5, N_A - 0.5]. Colour is the
// cost from black (the minimum) through red to yellow (the 99th percentile and above), with a colour bar
// labelled with the measure and its unit. A warping path is a white polyline through the cells' centres, at
// full precision whatever the raster's resolution. Matrices larger than the figure's raster (CostFigureSize::
// MaxCells, 700 cells a side at the default 1000 x 900 pixels) are pooled in f x f blocks by the mean or the
// minimum (similarity/cost_pooling.h), which the colour bar's label says: the panel has about as many pixels,
// so a finer raster would not show more. With the frame rates known, the axis titles give each take's
// duration in seconds.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/plot.h"
#include "similarity/cost_matrix.h"
#include "similarity/cost_pooling.h"
#include "similarity/dtw.h"

namespace mocap::apps {

inline constexpr int kMaxCostImageCells = 700;
inline constexpr int kCostFigureWidthPx = 1000, kCostFigureHeightPx = 900;

// A figure's size in pixels and the largest pooled raster that goes with it (about the panel's pixels: a
// finer raster would not show more).
struct CostFigureSize {
  int width_px = kCostFigureWidthPx, height_px = kCostFigureHeightPx;
  int MaxCells() const;  // kMaxCostImageCells at the default size, in proportion otherwise.
};
// "WxH" (each 200-8000) -> a size; UsageError naming the option otherwise.
CostFigureSize ParseCostFigureSize(const std::string& text, const std::string& option);

struct CostFigureLabels {
  std::string a_name, b_name;           // The takes, as the axis titles name them.
  std::string cost_label;               // The colour bar's label: the measure and its unit.
  std::string title;                    // Empty: "Cost matrix, A = <a_name>, B = <b_name>".
  double a_rate_hz = 0, b_rate_hz = 0;  // > 0: the axis titles add the rate and the duration in seconds.
};

// The figure of a pooled cost matrix (similarity/cost_pooling.h) with an optional warping path (cells of the
// matrix pooled); cells never computed (NaN) are white.
PlotFigure CostMatrixFigure(const PooledCostMatrix& pooled, const DtwPath& path_cells,
                            const CostFigureLabels& labels, const CostFigureSize& size = {});
// A whole matrix, pooled by the mean to size.MaxCells().
PlotFigure CostMatrixFigure(const CostMatrix& cost, const DtwPath& path_cells, const CostFigureLabels& labels,
                            const CostFigureSize& size = {});

// Writes CostMatrixFigure as a PNG, atomically. Throws mocap::Error naming path when it cannot.
void WriteCostMatrixPng(const std::filesystem::path& path, const PooledCostMatrix& pooled,
                        const DtwPath& path_cells, const CostFigureLabels& labels,
                        const CostFigureSize& size = {});
void WriteCostMatrixPng(const std::filesystem::path& path, const CostMatrix& cost, const DtwPath& path_cells,
                        const CostFigureLabels& labels, const CostFigureSize& size = {});

// The name of the take a motion file holds, for titles: its stem, or, for the fixed file names mocap writes
// into a stage folder (DIR/takes/<take>/ik/motion.bvh, .../ik/angles.csv, .../reconstruct/markers.c3d,
// .../warped.bvh), the take folder's name.
std::string TakeName(const std::filesystem::path& motion_path);

// "d^q (no unit)", "d^q geodesic (rotation angle / pi, no unit)", "d^p (m^2)", "d^p rms (m)", ...
std::string CostLabel(const CostOptions& options);

// --max-memory, --image-size, --pooling: how compare and selfsim bound their memory and draw their figure.
struct MatrixOutputOptions {
  std::string max_memory;  // Empty: DefaultMemoryBudget() (apps/memory_budget.h).
  std::string image_size = "1000x900";
  std::string pooling = "mean";
  void Add(CLI::App& app, const std::string& figure_file);
  // Parsed (UsageError naming the option when one is malformed).
  std::int64_t BudgetBytes() const;
  CostFigureSize FigureSize() const;
  CostPooling Pooling() const;
};

// --cost, --rho, --weights, --geodesic, --include-root, --points-normalization.
struct CostCommandOptions {
  std::string cost = "quat";
  int rho = 5;
  std::string weights_file;
  bool geodesic = false;
  bool include_root = false;
  std::string points_normalization = "sum";
  void Add(CLI::App& app);
  // Resolves the options for motions with these joints (reads the weights file).
  CostOptions Resolve(const std::vector<std::string>& joint_names) const;
};

}  // namespace mocap::apps
