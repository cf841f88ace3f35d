// calib/reprojection_tally.h — the reprojection figures every calibration reports, per camera and overall:
// points used, outliers, RMS of the error's norm (OpenCV's convention), the per-axis noise the residuals
// imply, and the image's coverage by used points (share of a 4 x 4 grid of cells holding one).
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "core/camera.h"

namespace mocap {

// For 2-D Gaussian errors of standard deviation sigma per axis, the median of the error's norm is
// sqrt(2 ln 2) sigma: a robust sigma is the median norm divided by this.
inline constexpr double kRayleighMedianPerSigma = 1.1774100225154747;

class ReprojectionTally {
 public:
  explicit ReprojectionTally(const std::vector<Camera>& cameras);

  void AddInlier(int camera, const Eigen::Vector2d& pixel_px, const Eigen::Vector2d& residual_px);
  void AddOutlier(int camera) { ++cameras_[camera].outliers; }

  int NumPoints(int camera) const { return cameras_[camera].points; }
  int NumOutliers(int camera) const { return cameras_[camera].outliers; }
  double RmsPx(int camera) const;             // sqrt(mean |r|^2) over the camera's inliers; 0 without any.
  double CoverageFraction(int camera) const;  // In [0, 1].
  // |r| of every inlier of the camera, in the order added (for histograms).
  const std::vector<float>& ResidualNormsPx(int camera) const { return cameras_[camera].norms_px; }
  int NumPoints() const { return points_; }
  double RmsPx() const;  // All cameras.
  // sqrt(sum |r|^2 / (2 n - p)) for n points and p free parameters; 0 when 2 n <= p.
  double ResidualSigmaPx(int num_parameters) const;

 private:
  struct PerCamera {
    int width_px = 0, height_px = 0;
    int points = 0, outliers = 0;
    double sum_sq = 0;
    std::array<bool, 16> cells{};
    std::vector<float> norms_px{};
  };
  std::vector<PerCamera> cameras_;
  int points_ = 0;
  double sum_sq_ = 0;
};

}  // namespace mocap
