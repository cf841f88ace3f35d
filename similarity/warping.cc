#include "similarity/warping.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace mocap {

namespace {

std::vector<double> MeanOther(const DtwPath& path, int size, bool by_a) {
  MOCAP_CHECK(size > 0, "empty axis");
  std::vector<double> sum(size, 0);
  std::vector<int> count(size, 0);
  for (const PathCell& cell : path) {
    const int key = by_a ? cell.a : cell.b, value = by_a ? cell.b : cell.a;
    MOCAP_CHECK(key >= 0 && key < size, "path cell (" << cell.a << ", " << cell.b << ") out of range");
    sum[key] += value;
    ++count[key];
  }
  for (int k = 0; k < size; ++k) {
    MOCAP_CHECK(count[k] > 0, "the path skips " << (by_a ? "row " : "column ") << k);
    sum[k] /= count[k];
  }
  return sum;
}

}  // namespace

std::vector<double> WarpFunction(const DtwPath& path, int rows) { return MeanOther(path, rows, true); }
std::vector<double> InverseWarpFunction(const DtwPath& path, int cols) {
  return MeanOther(path, cols, false);
}

Motion ResampleMotion(const Motion& motion, std::span<const double> frames, double frame_rate_hz) {
  MOCAP_CHECK(motion.NumFrames() > 0, "cannot resample an empty motion");
  MOCAP_CHECK(std::isfinite(frame_rate_hz) && frame_rate_hz > 0, "frame rate must be positive");
  Motion out(motion.JointNames(), static_cast<int>(frames.size()), frame_rate_hz);
  const int last = motion.NumFrames() - 1;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    MOCAP_CHECK(std::isfinite(frames[k]), "non-finite resampling time at " << k);
    const double t = std::clamp(frames[k], 0.0, static_cast<double>(last));
    const int f0 = std::min(static_cast<int>(std::floor(t)), last), f1 = std::min(f0 + 1, last);
    const double u = t - f0;
    const int frame = static_cast<int>(k);
    out.RootPositionInWorld(frame) =
        (1 - u) * motion.RootPositionInWorld(f0) + u * motion.RootPositionInWorld(f1);
    for (int j = 0; j < motion.NumJoints(); ++j) {
      out.LocalRotation(frame, j) =
          motion.LocalRotation(f0, j).slerp(u, motion.LocalRotation(f1, j)).normalized();
    }
  }
  return out;
}

Motion WarpMotion(const Motion& b, const DtwPath& path, int a_num_frames, double a_frame_rate_hz) {
  const std::vector<double> times = WarpFunction(path, a_num_frames);
  return ResampleMotion(b, times, a_frame_rate_hz);
}

}  // namespace mocap
