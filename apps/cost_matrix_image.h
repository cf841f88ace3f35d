// apps/cost_matrix_image.h — drawing cost matrices as the article does (its Figures 8 and 9), and the options
// that compare and selfsim share.
//
// The figure (apps/plot.h, PLplot): B's frames run along the horizontal axis (left to right), A's along the
// vertical axis from the bottom up, both in frames with tick labels, the axis titles naming the takes; cell
// (a, b) is centred on (x = b, y = a), so the window is [-0.5, N_B - 0.5] x [-0.5, N_A - 0.5]. Colour is the
// cost from black (the minimum) through red to yellow (the 99th percentile and above), with a colour bar
// labelled with the measure and its unit. A warping path is a white polyline through the cells' centres, at
// full precision whatever the raster's resolution. Matrices larger than kMaxCostImageCells a side are pooled
// by the mean of f x f blocks (f the smallest integer that brings them within it; the last block of a row or
// column averages the cells it has), which the title says: the panel has about as many pixels, so a finer
// raster would not show more.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/plot.h"
#include "similarity/cost_matrix.h"
#include "similarity/dtw.h"

namespace mocap::apps {

inline constexpr int kMaxCostImageCells = 700;
inline constexpr int kCostFigureWidthPx = 1000, kCostFigureHeightPx = 900;

struct PooledMatrix {
  int rows = 0, cols = 0;
  int factor = 1;              // Each cell is the mean of up to factor x factor cells of the input.
  std::vector<double> values;  // rows * cols, row-major; row 0 is the input's row 0.
};

// Pools by the mean so that neither side exceeds max_side (>= 1); factor 1 (a copy) when it already fits.
PooledMatrix PoolByMean(const CostMatrix& cost, int max_side);

struct CostFigureLabels {
  std::string a_name, b_name;  // The takes, as the axis titles name them.
  std::string cost_label;      // The colour bar's label: the measure and its unit.
  std::string title;           // Empty: "Cost matrix, A = <a_name>, B = <b_name>".
};

// The figure of a non-empty cost matrix with an optional warping path (cells of the matrix).
PlotFigure CostMatrixFigure(const CostMatrix& cost, const DtwPath& path_cells,
                            const CostFigureLabels& labels);

// Writes CostMatrixFigure as a PNG, atomically. Throws mocap::Error naming path when it cannot.
void WriteCostMatrixPng(const std::filesystem::path& path, const CostMatrix& cost, const DtwPath& path_cells,
                        const CostFigureLabels& labels);

// The name of the take a motion file holds, for titles: its stem, or, for the fixed file names mocap writes
// into a stage folder (DIR/takes/<take>/ik/motion.bvh, .../warped.bvh), the take folder's name.
std::string TakeName(const std::filesystem::path& motion_path);

// "d^q (no unit)", "d^q geodesic (rotation angle / pi, no unit)", "d^p (m^2)", "d^p rms (m)", ...
std::string CostLabel(const CostOptions& options);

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
