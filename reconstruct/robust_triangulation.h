// reconstruct/robust_triangulation.h — one 3-D marker from the views that agree on it: the N-view DLT (or a
// given start, such as a tracked marker's prediction), refined to the least reprojection error
// (core/triangulation.h), then, while the worst view reprojects beyond a pixel threshold, that view is dropped
// and the point solved again. What is kept: the point, the views that made it, their reprojection RMS (px),
// the residual in metres (the RMS distance of the kept rays from the point: what C3D calls a point's
// residual), and whether the rays are too close to parallel for depth to be trusted.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "core/triangulation.h"

namespace mocap {

struct RobustTriangulationOptions {
  // Worst view allowed, pixels; beyond it the view is dropped. Five standard deviations of a 0.2 px centroid
  // noise: a merged blob or a neighbour's blob is usually further off.
  double max_reprojection_px = 1.0;
  int min_views = 2;  // Fewer views left: no point.
  // Widest angle between the lines of kept rays (in [0, 90]: opposite cameras see along one line) below this:
  // near_parallel.
  double min_ray_angle_deg = 2;
  // Two views whose rays meet at less than this give no point: depth error is the lateral error over the
  // angle's sine (0.5 mm across at 10 degrees is 3 mm along), and two views cannot reveal a wrong blob.
  double min_two_view_angle_deg = 10;
  void Check() const;  // Throws std::invalid_argument naming the bad field.
};

struct RobustTriangulation {
  Eigen::Vector3d point_in_world{0, 0, 0};
  std::vector<int> views;  // Indices of the kept views, ascending.
  double rms_reprojection_px = 0;
  double residual_m = 0;
  bool near_parallel = false;
};

// std::nullopt when fewer than min_views views are left, or no point lies in front of them. Views need
// pixels_per_unit set (TriangulationViewOf does) for the thresholds to be in pixels. With `start`, the DLT is
// skipped and the refinement starts there.
std::optional<RobustTriangulation> TriangulateRobustly(std::span<const TriangulationView> views,
                                                       const RobustTriangulationOptions& options,
                                                       const std::optional<Eigen::Vector3d>& start = {});

// Reprojection error of a point in one view, pixels; +infinity behind the camera.
double ReprojectionErrorPx(const TriangulationView& view, const Eigen::Vector3d& point_in_world);

}  // namespace mocap
