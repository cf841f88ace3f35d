// core/triangulation.h — a 3-D point from its views in two or more calibrated cameras (the math that
// calibration and reconstruction share).
//
// Views are given as undistorted normalised coordinates (x, y) = (X/Z, Y/Z) in each camera's frame
// (Camera::UndistortPixel), with the camera's pose cam_from_world. Linear triangulation (DLT, Hartley &
// Zisserman, "Multiple View Geometry", 12.2): each view gives the two rows x P3 - P1 and y P3 - P2 of a 2N x
// 4 system A X = 0, solved by the right singular vector of the smallest singular value.
#pragma once

#include <optional>
#include <span>

#include <Eigen/Core>

#include "core/rigid3.h"

namespace mocap {

struct TriangulationView {
  Rigid3d cam_from_world;
  Eigen::Vector2d normalized_xy{0, 0};  // Undistorted, normalised: a ray (x, y, 1) in the camera frame.
};

// The DLT point; std::nullopt with fewer than two views, when the system is degenerate (rays parallel
// within numerical precision: the point at infinity), or when the point is not in front of every camera.
std::optional<Eigen::Vector3d> TriangulateDlt(std::span<const TriangulationView> views);

// Angle between the rays of two views through a world point, radians: small angles mean depth is poorly
// determined.
double RayAngleRad(const Rigid3d& cam_a_from_world, const Rigid3d& cam_b_from_world,
                   const Eigen::Vector3d& point_in_world);

}  // namespace mocap
