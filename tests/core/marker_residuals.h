// tests/core/marker_residuals.h — a Ceres cost functor for the configuration tests: the model markers'
// positions minus their targets, with the configuration given as one parameter block per moving joint and,
// optionally, some segment and marker offsets as further 3-vector blocks (subject calibration).
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>
#include <ceres/ceres.h>
#include <ceres/manifold.h>
#include <ceres/product_manifold.h>

#include "core/forward_kinematics.h"
#include "core/model_parameters.h"

namespace mocap::testing {

class MarkerResiduals {
 public:
  // Parameter blocks, in order: one per joint with ConfigurationSize > 0 (ConfigurationBlocks), then
  // offset_in_parent of each joint in estimated_joints, then offset_in_segment of each marker in
  // estimated_markers. The model must outlive the functor.
  MarkerResiduals(const KinematicModel& model, std::vector<Eigen::Vector3d> targets,
                  std::vector<int> estimated_joints = {}, std::vector<int> estimated_markers = {})
      : model_(model),
        targets_(std::move(targets)),
        estimated_joints_(std::move(estimated_joints)),
        estimated_markers_(std::move(estimated_markers)),
        blocks_(ConfigurationBlocks(model)) {}

  // The joints that have a configuration block, in joint order.
  static std::vector<int> ConfigurationBlocks(const KinematicModel& model) {
    std::vector<int> blocks;
    for (int j = 0; j < model.NumJoints(); ++j) {
      if (ConfigurationSize(model.joint(j)) > 0) blocks.push_back(j);
    }
    return blocks;
  }

  template <typename T>
  bool operator()(T const* const* parameters, T* residuals) const {
    std::vector<T> q(model_.nq());
    size_t b = 0;
    for (; b < blocks_.size(); ++b) {
      const int joint = blocks_[b];
      for (int i = 0; i < ConfigurationSize(model_.joint(joint)); ++i) {
        q[model_.ConfigurationOffset(joint) + i] = parameters[b][i];
      }
    }
    ModelParameters<T> model_parameters = ModelParameters<T>::FromModel(model_);
    for (int joint : estimated_joints_) {
      model_parameters.offset_in_parent[joint] = Eigen::Map<const Eigen::Matrix<T, 3, 1>>(parameters[b++]);
    }
    for (int marker : estimated_markers_) {
      model_parameters.offset_in_segment[marker] = Eigen::Map<const Eigen::Matrix<T, 3, 1>>(parameters[b++]);
    }
    std::vector<Rigid3<T>> poses(model_.NumJoints());
    ForwardKinematics(model_, model_parameters, q.data(), poses.data());
    for (int m = 0; m < model_.NumMarkers(); ++m) {
      const Eigen::Matrix<T, 3, 1> error =
          MarkerPositionInWorld(model_, model_parameters, m, poses.data()) - targets_[m].cast<T>();
      for (int k = 0; k < 3; ++k) residuals[3 * m + k] = error[k];
    }
    return true;
  }

 private:
  const KinematicModel& model_;
  std::vector<Eigen::Vector3d> targets_;
  std::vector<int> estimated_joints_, estimated_markers_;
  std::vector<int> blocks_;
};

using MarkerCost = ceres::DynamicAutoDiffCostFunction<MarkerResiduals, 4>;
using FreeJointManifold = ceres::ProductManifold<ceres::EuclideanManifold<3>, ceres::EigenQuaternionManifold>;

// Adds to cost one parameter block per moving joint of the configuration q (MarkerResiduals' order) and
// returns the blocks' addresses in q.
inline std::vector<double*> AddConfigurationBlocks(const KinematicModel& model, double* q, MarkerCost* cost) {
  std::vector<double*> blocks;
  for (int joint : MarkerResiduals::ConfigurationBlocks(model)) {
    cost->AddParameterBlock(ConfigurationSize(model.joint(joint)));
    blocks.push_back(q + model.ConfigurationOffset(joint));
  }
  return blocks;
}

// Gives q's free and ball blocks (already in problem) the manifolds that kinematic_model.h names.
inline void SetConfigurationManifolds(const KinematicModel& model, double* q, ceres::Problem* problem) {
  for (int joint : MarkerResiduals::ConfigurationBlocks(model)) {
    double* block = q + model.ConfigurationOffset(joint);
    if (model.joint(joint).type == JointType::kFree) problem->SetManifold(block, new FreeJointManifold);
    if (model.joint(joint).type == JointType::kBall)
      problem->SetManifold(block, new ceres::EigenQuaternionManifold);
  }
}

// Solves a noise-free problem with stopping tolerances tight enough to end at machine precision (a last step
// below 1e-14 relative), not Ceres' defaults (1e-6 relative cost change).
inline ceres::Solver::Summary SolveNoiseFree(ceres::Problem* problem) {
  ceres::Solver::Options options;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-14;
  ceres::Solver::Summary summary;
  ceres::Solve(options, problem, &summary);
  return summary;
}

}  // namespace mocap::testing
