// similarity/joint_weights.h — the per-joint weights w_j of the local cost measures.
//
// Weights are non-negative and sum to 1 (so d^q lies in [0, 1] and d^p is a weighted mean over joints per
// frame). Default: uniform. A weights file overrides them by joint name: CSV with header `joint,weight`, one
// row per joint to override, relative weights (any non-negative scale); joints not listed keep the relative
// weight 1; the result is normalised to sum 1. A name the motion does not have is an error (a typo would
// otherwise silently do nothing).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace mocap {

// 1 / num_joints each.
Eigen::VectorXd UniformJointWeights(int num_joints);

// Divides by the sum. Throws std::invalid_argument on a negative or non-finite weight or a zero sum.
Eigen::VectorXd NormalizeJointWeights(const Eigen::VectorXd& weights);

// Reads a weights file (format above) for the given joints. Throws mocap::Error naming the file and line on a
// bad row, an unknown or repeated joint, or a negative weight, and when all weights are zero.
Eigen::VectorXd ReadJointWeights(const std::string& path, const std::vector<std::string>& joint_names);

}  // namespace mocap
