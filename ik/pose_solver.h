// ik/pose_solver.h — one frame of inverse kinematics: the configuration q of a model whose markers best fit
// their measured positions, by Levenberg-Marquardt on the configuration's tangent with analytic Jacobians.
//
// Minimises, over q (core/configuration.h: steps are q ⊕ delta, so quaternions stay unit):
//   sum_i w_i rho(|x_i(q) - target_i|^2)                         markers with a target (marker weights w_i)
//   + sum over priors p, entries k of (sigma_m / sd_pk)^2 |(q ⊖ q_p)_k|^2    priors toward given poses
// rho is the Cauchy loss with scale robust_scale_m (a mislabelled marker 5 cm off weighs 1/26 of a good one),
// applied by iteratively reweighted least squares: each iteration's weights come from the residuals at its
// start. Hinge and universal angles stay within the joint's limits: the step is projected onto them.
//
// Jacobians: a joint's tangent component k moves every point x of its subtree by omega_k x (x - o) + v_k in
// the world (o the joint's origin; omega_k, v_k its angular and linear velocity), from the derivative of
// ParentFromJoint (core/kinematic_model.h) with respect to the tangent, taken with Jets through
// IntegrateJoint: every joint type the core model has, including ones added later, is differentiated the
// same way. One forward kinematics pass per iteration gives all markers' rows.
//
// Cost per iteration for M markers on chains of depth D and nv tangent entries: forward kinematics, 3 M D
// Jacobian columns, the normal equations (M rows of 3 x (chain) blocks) and a dense Cholesky of nv x nv.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/kinematic_model.h"

namespace mocap {

struct PoseSolverOptions {
  double robust_scale_m = 0.02;  // Cauchy scale; <= 0: plain least squares.
  // Markers farther than this from the solved pose are left out and the frame solved again from its start
  // (up to three rounds); <= 0: none left out. 10 cm: well beyond a marker's misfit, and a marker alone on a
  // joint (a finger, an acromion) with a wrong label otherwise turns the joint towards it.
  double outlier_distance_m = 0.1;
  int max_iterations = 30;
  double step_tolerance = 1e-7;  // Stop when |delta| (radians, metres) is below this.
  // Or when a step lowers the cost by less than this fraction: directions the markers barely see (a
  // clavicle's axial rotation) keep taking small steps long after the pose is settled.
  double cost_tolerance = 1e-6;
  double initial_damping = 1e-4;  // Levenberg-Marquardt lambda, relative to the diagonal.
  double prior_sigma_m = 0.001;   // The marker error a prior's tangent unit is weighed against.
  void Check() const;             // Throws std::invalid_argument naming the bad field.
};

struct PoseSolution {
  int iterations = 0;
  double rms_m = 0;  // Over the markers with a target, unweighted, at the solution.
  double max_m = 0;
  int worst_marker = -1;
  int num_targets = 0;
  int num_dropped = 0;     // Targets left out beyond outlier_distance_m.
  int num_outliers = 0;    // Markers farther than 3 robust scales: mislabelled, or the pose is wrong there.
  double cost = 0;         // The objective at the solution (robust loss and priors).
  bool converged = false;  // The step or the cost decrease fell below its tolerance.
};

// A solver for one model; reusable across frames (it keeps its work space).
class PoseSolver {
 public:
  PoseSolver(const KinematicModel& model, const PoseSolverOptions& options);

  // A prior: a configuration and per-tangent-entry standard deviations (radians or metres; +inf: none on it).
  struct Prior {
    Eigen::VectorXd q, sd;
  };
  // Solves in place from *q. target_in_world: one entry per marker (std::nullopt: missing).
  PoseSolution Solve(const std::vector<std::optional<Eigen::Vector3d>>& target_in_world, Eigen::VectorXd* q,
                     const std::vector<const Prior*>& priors = {});

  const KinematicModel& model() const { return model_; }

 private:
  PoseSolution SolveOnce(const std::vector<std::optional<Eigen::Vector3d>>& target_in_world,
                         Eigen::VectorXd* q, const std::vector<const Prior*>& priors);

  const KinematicModel& model_;
  PoseSolverOptions options_;
  std::vector<std::vector<int>> chain_of_marker_;  // Joints from the marker's segment up to the root.
};

// Marker positions of the model at q (convenience: FK then markers).
std::vector<Eigen::Vector3d> ModelMarkerPositions(const KinematicModel& model, const Eigen::VectorXd& q);

}  // namespace mocap
