// core/triangulation.h — a 3-D point from its views in two or more calibrated cameras (the math that
// calibration and reconstruction share).
//
// Views are given as undistorted normalised coordinates (x, y) = (X/Z, Y/Z) in each camera's frame
// (Camera::UndistortPixel), with the camera's pose cam_from_world. Linear triangulation (DLT, Hartley &
// Zisserman, "Multiple View Geometry", 12.2): each view gives the two rows x P3 - P1 and y P3 - P2 of a 2N x
// 4 system A X = 0, solved by the right singular vector of the smallest singular value. The DLT minimises an
// algebraic error that weighs each view by its depth (far cameras count most, although their rays say least
// about the point), so it is a starting point: RefineTriangulation then minimises the reprojection error
// itself (Gauss-Newton with Levenberg damping on the three coordinates), the maximum-likelihood point for
// independent Gaussian pixel noise. Triangulate does both.
#pragma once

#include <optional>
#include <span>

#include <Eigen/Core>

#include "core/camera.h"
#include "core/rigid3.h"

namespace mocap {

struct TriangulationView {
  Rigid3d cam_from_world;
  Eigen::Vector2d normalized_xy{0, 0};  // Undistorted, normalised: a ray (x, y, 1) in the camera frame.
  // Pixels per normalised unit (the focal length, fx and fy), so that the refinement weighs the views by their
  // error in pixels; 1 weighs them in the normalised plane.
  Eigen::Vector2d pixels_per_unit{1, 1};
  // A confidence in the view, > 0: TriangulateWeightedDlt scales the view's rows by it. The other functions
  // ignore it.
  double weight = 1;
};

// The view of a pixel of a camera: undistorted, weighted by the focal lengths; std::nullopt when the pixel
// lies outside the region where the camera's distortion can be inverted (Camera::UndistortPixel).
std::optional<TriangulationView> TriangulationViewOf(const Camera& camera, const Eigen::Vector2d& pixel_px);

// The DLT point; std::nullopt with fewer than two views, when the system is degenerate (rays parallel
// within numerical precision: the point at infinity), or when the point is not in front of every camera.
std::optional<Eigen::Vector3d> TriangulateDlt(std::span<const TriangulationView> views);

// The DLT in pixels with each view's rows scaled by its weight, the confidence-weighted triangulation of
// markerless pipelines (Pose2Sim, Pagnon et al. 2021, "Pose2Sim: an end-to-end workflow for 3D markerless
// sports kinematics", Sensors 21(19) 6530): the rows are those of the pixel projection matrix K [R | t],
// u P3 - P1 and v P3 - P2, which for a pinhole K without skew are pixels_per_unit times the normalised rows,
// times weight. Unlike TriangulateDlt the rows are not normalised, so the result is the same point that
// pipeline computes from the same pixels. std::nullopt as TriangulateDlt (fewer than two views, a degenerate
// system, a point behind a camera).
std::optional<Eigen::Vector3d> TriangulateWeightedDlt(std::span<const TriangulationView> views);

struct TriangulationRefinementOptions {
  int max_iterations = 10;
  double step_tolerance_m = 1e-10;  // Stop when an accepted step is shorter than this.
};

// The point minimising the sum over views of |pixels_per_unit .* (projection - normalized_xy)|^2, from an
// initial point (the DLT's); std::nullopt with fewer than two views or when the result is not in front of
// every camera. Distortion is not modelled here: the views are undistorted, and weighing them by the focal
// length treats the local scale of the distortion as 1 (a few per cent at the edge of a lab lens, which
// makes the weights slightly off, not the point biased).
std::optional<Eigen::Vector3d> RefineTriangulation(std::span<const TriangulationView> views,
                                                   const Eigen::Vector3d& initial_point_in_world,
                                                   const TriangulationRefinementOptions& options = {});

// TriangulateDlt, then RefineTriangulation.
std::optional<Eigen::Vector3d> Triangulate(std::span<const TriangulationView> views,
                                           const TriangulationRefinementOptions& options = {});

// Angle between the rays of two views through a world point, radians: small angles mean depth is poorly
// determined.
double RayAngleRad(const Rigid3d& cam_a_from_world, const Rigid3d& cam_b_from_world,
                   const Eigen::Vector3d& point_in_world);

}  // namespace mocap
