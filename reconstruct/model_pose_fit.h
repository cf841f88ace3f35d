// reconstruct/model_pose_fit.h — a model's pose, and optionally its segment scales, fitted to 3-D points of
// some of its markers: what labelling needs to predict where the markers it has not named yet are.
//
// It is not inverse kinematics (ik/ is that: limits, marker weights, coordinate tasks, whole takes): a
// robust least-squares fit of one pose, from a given start, using core's forward kinematics only (the guide's
// layering keeps reconstruct/ off ik/).
//
// Unknowns: the tangent v of the model's configuration at the start q0 (core/configuration.h), so that the
// pose is q = q0 ⊕ v and quaternions stay unit without a manifold; with fit_segment_scales, one scale s_j
// per segment as sim/subject.h defines it (s_j multiplies the offsets of j's child joints and of j's markers).
// Cost, minimised with Ceres (Levenberg-Marquardt, dense QR):
//   sum over markers with a target of  rho(|x_i(q, s) - target_i|^2)       rho = Cauchy, scale robust_scale_m
//   + sum over non-root tangent entries of  (marker_sd_m * v_k / pose_prior_sd_rad)^2
//   + sum over segments of  (marker_sd_m * (s_j / s0_j - 1) / scale_prior_sd)^2
// The priors are weak: they hold the angles that no target constrains (a hand without markers) where they
// started and keep scales near their start, in the units of a marker's misfit.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/kinematic_model.h"

namespace mocap {

struct ModelPoseFitOptions {
  bool fit_segment_scales = false;
  double robust_scale_m = 0.02;    // Cauchy scale: a point this far off weighs half as much as a close one.
  double marker_sd_m = 0.01;       // Expected misfit of a marker (soft tissue, placement): the priors' unit.
  double pose_prior_sd_rad = 1.0;  // Per tangent entry, about the start; weak.
  double scale_prior_sd = 0.1;     // Relative, about the start: the spread of segment lengths across people.
  int max_iterations = 50;
  void Check() const;  // Throws std::invalid_argument naming the bad field.
};

struct ModelPoseFit {
  Eigen::VectorXd q;                  // The fitted configuration (nq).
  std::vector<double> segment_scale;  // Per joint: fitted, or the start's when not fitted.
  std::vector<double> distance_m;     // Per marker: |x_i - target_i|, NaN where no target.
  double rms_m = 0;                   // Over the markers with a target.
  int num_targets = 0;
};

// target_in_world has one entry per model marker (std::nullopt: not seen). initial_scale is empty (all 1) or
// one per joint. Fewer than three targets: the start is returned unchanged. Sizes checked
// (std::invalid_argument).
ModelPoseFit FitModelPose(const KinematicModel& model,
                          const std::vector<std::optional<Eigen::Vector3d>>& target_in_world,
                          const Eigen::VectorXd& initial_q, const std::vector<double>& initial_scale,
                          const ModelPoseFitOptions& options);

// The model with segment scales applied (sim/subject.h's meaning; capsule ends scale with their segment,
// radii do not). segment_scale has one entry per joint, each > 0 (std::invalid_argument otherwise).
KinematicModel ScaledModel(const KinematicModel& model, const std::vector<double>& segment_scale);

// World positions of every marker of the model in pose q with segment scales (empty: all 1).
std::vector<Eigen::Vector3d> ScaledMarkerPositions(const KinematicModel& model, const Eigen::VectorXd& q,
                                                   const std::vector<double>& segment_scale);

}  // namespace mocap
