// apps/cost_matrix_image.h — drawing cost matrices as the article does, and the options that compare and
// selfsim share.
//
// Image: B's frames run along the horizontal axis (left to right), A's along the vertical axis from the
// bottom up; colour is the cost from black (lowest) through red to yellow (at the 99th percentile and above),
// so higher cost is brighter and redder; a warping path is drawn in white. Small matrices are enlarged by an
// integer factor (larger side at least 512 px), large ones reduced by area averaging (larger side at most
// 4096 px).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

#include "similarity/cost_matrix.h"
#include "similarity/dtw.h"

namespace mocap::apps {

void WriteCostMatrixPng(const std::string& path, const CostMatrix& cost, const DtwPath& path_cells = {});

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
