// similarity/point_cloud_distance.h — the local cost d^p between two poses: the point-cloud distance of Kovar
// & Gleicher ("Automated extraction and parameterization of motions in large data sets", 2004), with the
// optimal planar alignment of Kovar, Gleicher & Pighin ("Motion Graphs", 2002).
//
// Definition. For frame m of motion A and frame n of motion B, with window radius rho and joint weights w_j:
//   d^p(m, n) = min over theta, x0, z0 of  sum_{t=-rho..rho} sum_j w_j || p^j_{m+t} - T p'^j_{n+t} ||^2,
// where p are A's joint positions, p' are B's (metres, world frame, Y up) and T = T_{theta,x0,z0} rotates
// about the vertical y axis by theta (right-hand rule: x' cos + z' sin, -x' sin + z' cos) and then translates
// by (x0, 0, z0). Frames that a window needs before the first or after the last frame of a motion repeat that
// first or last frame (so every window has 2 rho + 1 frames and every pair of frames has a cost).
//
// Closed form (Kovar, Gleicher & Pighin 2002, with atan2 so that the minimum, not the maximum, is taken).
// Over all points i of both windows with weights w_i, W = sum w_i, xbar = sum w_i x_i, x'bar = sum w_i x'_i
// etc.:
//   A = sum w (x x' + z z') - (xbar x'bar + zbar z'bar) / W,
//   B = sum w (x z' - x' z) - (xbar z'bar - x'bar zbar) / W,
//   theta = atan2(B, A),
//   x0 = (xbar - x'bar cos theta - z'bar sin theta) / W,
//   z0 = (zbar + x'bar sin theta - z'bar cos theta) / W,
//   minimum = sum w (y - y')^2 + [sum w (x^2 + z^2) - (xbar^2 + zbar^2) / W]
//                              + [sum w (x'^2 + z'^2) - (x'bar^2 + z'bar^2) / W] - 2 sqrt(A^2 + B^2).
// The value is invariant to rotating either motion about y and translating it in x and z, and not to tilting
// it.
//
// Units: the default value is the article's weighted sum of squares, m^2 (weights summing to 1 per frame, so
// it is 2 rho + 1 times a per-frame weighted mean). Normalised variants (options): divided by the window's
// frame count 2 rho + 1 (the weighted mean squared distance per point, m^2), and/or its square root (m).
#pragma once

#include <span>

#include <Eigen/Core>

namespace mocap {

struct PointCloudDistanceOptions {
  int window_radius = 5;               // rho, frames. 0 compares single poses.
  bool divide_by_window_size = false;  // Divide by 2 rho + 1 (with weights summing to 1: mean per point).
  bool square_root = false;            // Take the square root last (metres).
  void Check() const;                  // Throws std::invalid_argument naming the bad field.
  // The raw weighted sum of squares -> the reported value.
  double Normalize(double sum_of_squares) const;
};

// The optimal planar alignment of cloud b onto cloud a and the minimum of sum w_i ||a_i - T b_i||^2.
struct PlanarAlignment {
  double theta_rad = 0;  // Rotation of b about y.
  double x0_m = 0, z0_m = 0;
  double sum_of_squares = 0;  // The minimum, m^2 (clamped at 0 against rounding).
};

// Closed form above for paired points a_i, b_i with weights w_i >= 0 (sum > 0). Throws std::invalid_argument
// on unequal sizes or a zero weight sum.
PlanarAlignment AlignPointCloudsAboutY(std::span<const Eigen::Vector3d> a, std::span<const Eigen::Vector3d> b,
                                       std::span<const double> weights);

// sum w_i ||a_i - T b_i||^2 for a given transform (the objective the closed form minimises).
double AlignedSumOfSquares(std::span<const Eigen::Vector3d> a, std::span<const Eigen::Vector3d> b,
                           std::span<const double> weights, double theta_rad, double x0_m, double z0_m);

struct PoseFeatures;

// d^p(m, n) by the definition: builds both windows (edge frames repeated) and applies the closed form. The
// plain reference for the fast cost matrix; joint_weights has one weight per joint (normalised by the
// caller).
double PointCloudDistance(const PoseFeatures& a, int m, const PoseFeatures& b, int n,
                          const Eigen::VectorXd& joint_weights, const PointCloudDistanceOptions& options);

}  // namespace mocap
