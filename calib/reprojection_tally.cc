#include "calib/reprojection_tally.h"

#include <algorithm>
#include <cmath>

namespace mocap {

ReprojectionTally::ReprojectionTally(const std::vector<Camera>& cameras) {
  for (const Camera& c : cameras) cameras_.push_back({c.width_px, c.height_px});
}

void ReprojectionTally::AddInlier(int camera, const Eigen::Vector2d& pixel_px,
                                  const Eigen::Vector2d& residual_px) {
  PerCamera& c = cameras_[camera];
  ++c.points;
  ++points_;
  c.sum_sq += residual_px.squaredNorm();
  c.norms_px.push_back(static_cast<float>(residual_px.norm()));
  sum_sq_ += residual_px.squaredNorm();
  const int cx = std::clamp(static_cast<int>(4 * (pixel_px.x() + 0.5) / c.width_px), 0, 3);
  const int cy = std::clamp(static_cast<int>(4 * (pixel_px.y() + 0.5) / c.height_px), 0, 3);
  c.cells[4 * cy + cx] = true;
}

double ReprojectionTally::RmsPx(int camera) const {
  const PerCamera& c = cameras_[camera];
  return c.points > 0 ? std::sqrt(c.sum_sq / c.points) : 0;
}

double ReprojectionTally::CoverageFraction(int camera) const {
  const std::array<bool, 16>& cells = cameras_[camera].cells;
  return std::count(cells.begin(), cells.end(), true) / 16.0;
}

double ReprojectionTally::RmsPx() const { return points_ > 0 ? std::sqrt(sum_sq_ / points_) : 0; }

double ReprojectionTally::ResidualSigmaPx(int num_parameters) const {
  const int dof = 2 * points_ - num_parameters;
  return dof > 0 ? std::sqrt(sum_sq_ / dof) : 0;
}

}  // namespace mocap
