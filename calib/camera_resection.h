// calib/camera_resection.h — a camera's pose from known 3-D points and their images (resection, the
// perspective-n-point problem), for a camera that shares too few wand frames with any other camera for an
// essential matrix but sees wand points that placed cameras have triangulated.
//
// Method: OpenCV solvePnPRansac on normalised image coordinates (undistorted with the camera's intrinsics,
// divided by the focal length: the camera matrix is the identity), then solvePnPRefineLM on the inliers.
// The inliers must be enough and not collinear: a rotation about the line through collinear points (one wand
// frame's three markers) leaves their images unchanged, so one wand frame never fixes a pose, however many
// points it gives; two frames of different wand directions (or positions off one line) do.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/rigid3.h"

namespace mocap {

struct CameraResectionOptions {
  double ransac_threshold = 3.0 / 1400;  // On normalised coordinates: pixels over the focal length.
  int min_inliers = 6;
  // The inliers' RMS distance from their best-fitting 3-D line must reach this (metres).
  double min_line_distance_m = 0.02;
  void Check() const;  // Throws std::invalid_argument naming the bad field.
};

struct CameraResection {
  Rigid3d cam_from_world;
  std::vector<bool> inliers;  // Per point, against ransac_threshold at the refined pose.
  int num_inliers = 0;
  double line_distance_m = 0;  // The inliers' RMS distance from their best-fitting line.
};

// points_in_world_m[i] is seen at xy_normalised[i] (x / z, y / z in the camera). std::nullopt when RANSAC
// finds no pose, when fewer than min_inliers points agree with it, when the inliers are collinear (below
// min_line_distance_m) or when an inlier lies behind the camera.
std::optional<CameraResection> ResectCamera(const std::vector<Eigen::Vector3d>& points_in_world_m,
                                            const std::vector<Eigen::Vector2d>& xy_normalised,
                                            const CameraResectionOptions& options);

}  // namespace mocap
