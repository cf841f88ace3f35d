// similarity/warping.h — using a warping path: the time map it defines, and motion B resampled onto A's
// timeline so that the two play side by side in sync.
#pragma once

#include <span>
#include <vector>

#include "core/motion.h"
#include "similarity/dtw.h"

namespace mocap {

// For each frame i of A (0..rows-1), the real-valued frame of B the path pairs with it: the mean of the b of
// the path's cells in row i (a horizontal run maps to its middle). Throws std::invalid_argument unless every
// row occurs.
std::vector<double> WarpFunction(const DtwPath& path, int rows);
// The inverse view: for each frame of B (0..cols-1), the mean a of the path's cells in column n.
std::vector<double> InverseWarpFunction(const DtwPath& path, int cols);

// The motion sampled at real-valued frames (clamped to [0, NumFrames()-1]): root position linearly, every
// local rotation by slerp between the neighbouring frames (shortest arc). The result has frames.size() frames
// at frame_rate_hz.
Motion ResampleMotion(const Motion& motion, std::span<const double> frames, double frame_rate_hz);

// B on A's timeline: ResampleMotion(b, WarpFunction(path, a_num_frames), a_frame_rate_hz), path from DTW of A
// (rows) against B (columns).
Motion WarpMotion(const Motion& b, const DtwPath& path, int a_num_frames, double a_frame_rate_hz);

}  // namespace mocap
