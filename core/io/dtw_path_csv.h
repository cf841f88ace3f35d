// core/io/dtw_path_csv.h — path.csv, a DTW warping path: header a_frame,b_frame, one row per cell in path
// order (A the rows of the cost matrix, B the columns; frames from 0), as `mocap compare` writes it.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace mocap {

// The cells (a_frame, b_frame) in file order. A warping path is monotone: from one cell to the next neither
// frame decreases and at least one increases. Throws mocap::Error naming the file and the line for a
// missing column, a bad or negative frame, a cell that goes back or repeats, or a file without cells.
std::vector<std::pair<int, int>> ReadDtwPathCsv(const std::string& path);

}  // namespace mocap
