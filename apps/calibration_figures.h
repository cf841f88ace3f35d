// apps/calibration_figures.h — the figures mocap calibrate draws beside rig.json (apps/plot.h):
//
// - camera_layout.png: the rig in its world frame (Y up, guide section 3) in two panels of equal scale, from
//   above (x to the right, z downwards: the floor as seen looking down the y axis) and from the side (x to
//   the right, y up: seen looking along -z). Cameras are red points with their names and a short line along
//   the optical axis; the points the calibration solved (the wand's markers of every frame used, or the
//   target's points in every frame) are small blue dots. Axes in metres.
// - reprojection_histograms.png: one panel per camera in a grid, the norm of every final inlier's
//   reprojection error (px) in equal bins shared by all panels, count upwards; titled with the camera's name,
//   its RMS and its number of points.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "apps/plot.h"
#include "core/camera_rig.h"

namespace mocap::apps {

inline constexpr char kCameraLayoutPng[] = "camera_layout.png";
inline constexpr char kReprojectionHistogramsPng[] = "reprojection_histograms.png";
inline constexpr int kReprojectionHistogramBins = 25;

struct CameraResiduals {
  std::string name;
  double rms_px = 0;                // As the calibration reports it.
  std::vector<float> residuals_px;  // Norms of the final inliers' reprojection errors.
};

// points_name says what the points are in the titles ("wand sweep", "target points").
PlotFigure CameraLayoutFigure(const CameraRig& rig, const std::vector<Eigen::Vector3d>& points_in_world,
                              const std::string& points_name);

PlotFigure ReprojectionHistogramsFigure(const std::vector<CameraResiduals>& cameras);

// Writes both figures into folder and returns their file names (for report.json). Throws mocap::Error naming
// the file that could not be drawn or written.
std::vector<std::string> WriteCalibrationFigures(const std::filesystem::path& folder, const CameraRig& rig,
                                                 const std::vector<Eigen::Vector3d>& points_in_world,
                                                 const std::string& points_name,
                                                 const std::vector<CameraResiduals>& cameras);

}  // namespace mocap::apps
