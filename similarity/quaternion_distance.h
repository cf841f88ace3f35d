// similarity/quaternion_distance.h — the local cost d^q between two poses, from their local joint rotations.
//
//   d^q(m, n) = 1 - sum_j w_j |<q^j_m, q'^j_n>|                         (default, "inner product")
//   d^q(m, n) = sum_j w_j (2 / pi) acos |<q^j_m, q'^j_n>|                (geodesic option)
// with unit quaternions q (A) and q' (B) and weights summing to 1, so d^q lies in [0, 1]: 0 for equal poses.
// The absolute value makes q and -q (the same rotation) equal. The geodesic form is the rotation angle
// between the two local rotations divided by pi; the default is 1 - cos(angle / 2) averaged, cheaper and
// close to it for small angles.
//
// The root joint (joint 0) carries the global orientation and is excluded by default (its weight set to 0 and
// the others renormalised), so that d^q is invariant to global translation and rotation; it is invariant to
// scale since it uses no lengths. No window: d^q compares single frames.
#pragma once

#include <Eigen/Core>

namespace mocap {

struct PoseFeatures;

struct QuaternionDistanceOptions {
  bool include_root = false;  // Keep the root's global orientation (then d^q depends on the heading).
  bool geodesic = false;      // The geodesic variant above (scalar acos per joint: slower).
};

// The weights the measure actually uses: joint_weights (one per joint of `features`) with the root's set to 0
// unless include_root, and those of joints that do not rotate (PoseFeatures::rotates) set to 0, renormalised
// to sum 1. Throws std::invalid_argument when nothing is left.
Eigen::VectorXd QuaternionDistanceWeights(const PoseFeatures& features, const Eigen::VectorXd& joint_weights,
                                          const QuaternionDistanceOptions& options);

// d^q(m, n) by the definition (the plain reference). `weights` as returned by QuaternionDistanceWeights.
double QuaternionDistance(const PoseFeatures& a, int m, const PoseFeatures& b, int n,
                          const Eigen::VectorXd& weights, const QuaternionDistanceOptions& options);

// The blocked kernel: rows [i0, i1) of A against columns [j0, j1) of B into out(i - i0, j - j0), a row-major
// block with row stride `stride`. Processes 4 rows of A at a time against tiles of B's frames; the innermost
// loop runs over B's frames (contiguous in PoseFeatures::rotations_wxyz) and vectorises. Flops per cell: 9
// per joint with non-zero weight (4 mul + 3 add for the dot product, |.|, 1 multiply-add into the sum).
void QuaternionDistanceBlock(const PoseFeatures& a, const PoseFeatures& b, const Eigen::VectorXd& weights,
                             const QuaternionDistanceOptions& options, int i0, int i1, int j0, int j1,
                             double* out, Eigen::Index stride);

}  // namespace mocap
