// ik/pose_solver.cc — Levenberg-Marquardt over the configuration's tangent with joint twists (see the header).
#include "ik/pose_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <ceres/jet.h>

#include "core/configuration.h"
#include "core/forward_kinematics.h"
#include "core/rigid3.h"

namespace mocap {

namespace {

constexpr int kMaxJointTangent = 6;
using Jet = ceres::Jet<double, kMaxJointTangent>;

// The world-frame twist of each tangent entry of every joint at the pose: x moves by w x (x - origin) + v.
struct Twists {
  std::vector<Eigen::Vector3d> angular, linear;  // Per tangent entry (nv).
  std::vector<Eigen::Vector3d> origin;           // Per joint: its frame's origin in the world.
};

void ComputeTwists(const KinematicModel& model, const Eigen::VectorXd& q,
                   const std::vector<Rigid3d>& world_from_segment, Twists* twists) {
  twists->angular.resize(model.nv());
  twists->linear.resize(model.nv());
  twists->origin.resize(model.NumJoints());
  for (int j = 0; j < model.NumJoints(); ++j) {
    const Joint& joint = model.joint(j);
    twists->origin[j] = world_from_segment[j].translation;
    const int nv = TangentSize(joint), nq = ConfigurationSize(joint);
    if (nv == 0) continue;
    Jet q_jet[7], delta[kMaxJointTangent], q_plus[7];
    const int iq = model.ConfigurationOffset(j), iv = model.TangentOffset(j);
    for (int k = 0; k < nq; ++k) q_jet[k] = Jet(q[iq + k]);
    for (int k = 0; k < nv; ++k) delta[k] = Jet(0.0, k);
    IntegrateJoint(joint, q_jet, delta, q_plus);
    const Eigen::Matrix<Jet, 3, 1> offset = joint.offset_in_parent.cast<Jet>();
    const Rigid3<Jet> parent_from_joint = ParentFromJoint<Jet>(joint, offset, q_plus);
    const Eigen::Matrix<Jet, 3, 3> r = parent_from_joint.rotation.toRotationMatrix();
    Eigen::Matrix3d r0;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) r0(a, b) = r(a, b).a;
    const Eigen::Matrix3d world_from_parent =
        joint.parent < 0 ? Eigen::Matrix3d::Identity() : world_from_segment[joint.parent].RotationMatrix();
    for (int k = 0; k < nv; ++k) {
      Eigen::Matrix3d r_dot;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) r_dot(a, b) = r(a, b).v[k];
      const Eigen::Matrix3d omega_hat = r_dot * r0.transpose();  // Skew-symmetric, in the parent's frame.
      const Eigen::Vector3d omega(omega_hat(2, 1), omega_hat(0, 2), omega_hat(1, 0));
      const Eigen::Vector3d velocity(parent_from_joint.translation[0].v[k],
                                     parent_from_joint.translation[1].v[k],
                                     parent_from_joint.translation[2].v[k]);
      twists->angular[iv + k] = world_from_parent * omega;
      twists->linear[iv + k] = world_from_parent * velocity;
    }
  }
}

// Angles of hinge and universal joints moved into their limits; a coordinate joint's clamped coordinates
// into their range and its locked ones back to their default value.
void ClampToLimits(const KinematicModel& model, Eigen::VectorXd* q) {
  for (int j = 0; j < model.NumJoints(); ++j) {
    const Joint& joint = model.joint(j);
    if (joint.type == JointType::kCoordinate) {
      for (std::size_t k = 0; k < joint.coordinates.size(); ++k) {
        const Coordinate& c = joint.coordinates[k];
        double& value = (*q)[model.ConfigurationOffset(j) + static_cast<int>(k)];
        if (c.locked) value = c.default_value;
        if (c.clamped) value = std::clamp(value, c.range.first, c.range.second);
      }
      continue;
    }
    if (joint.type != JointType::kHinge && joint.type != JointType::kUniversal) continue;
    for (std::size_t k = 0; k < joint.limits_rad.size(); ++k) {
      double& angle = (*q)[model.ConfigurationOffset(j) + static_cast<int>(k)];
      angle = std::clamp(angle, joint.limits_rad[k].first, joint.limits_rad[k].second);
    }
  }
}

}  // namespace

void PoseSolverOptions::Check() const {
  if (max_iterations < 1) throw std::invalid_argument("PoseSolverOptions.max_iterations must be >= 1");
  if (!(step_tolerance > 0)) throw std::invalid_argument("PoseSolverOptions.step_tolerance must be positive");
  if (!(initial_damping > 0))
    throw std::invalid_argument("PoseSolverOptions.initial_damping must be positive");
  if (!(cost_tolerance >= 0)) throw std::invalid_argument("PoseSolverOptions.cost_tolerance must be >= 0");
  if (!(prior_sigma_m > 0)) throw std::invalid_argument("PoseSolverOptions.prior_sigma_m must be positive");
  if (!std::isfinite(robust_scale_m))
    throw std::invalid_argument("PoseSolverOptions.robust_scale_m must be finite");
}

std::vector<Eigen::Vector3d> ModelMarkerPositions(const KinematicModel& model, const Eigen::VectorXd& q) {
  return MarkerPositionsInWorld(model, SegmentPosesInWorld(model, q));
}

PoseSolver::PoseSolver(const KinematicModel& model, const PoseSolverOptions& options)
    : model_(model), options_(options) {
  options_.Check();
  for (const Marker& m : model.markers()) {
    std::vector<int> chain;
    for (int j = m.segment; j >= 0; j = model.joint(j).parent) chain.push_back(j);
    chain_of_marker_.push_back(std::move(chain));
  }
  for (const Joint& joint : model.joints())
    if (TangentSize(joint) > kMaxJointTangent)
      throw std::invalid_argument("PoseSolver: joint '" + joint.name + "' has too many coordinates");
}

PoseSolution PoseSolver::Solve(const std::vector<std::optional<Eigen::Vector3d>>& target_in_world,
                               Eigen::VectorXd* q, const std::vector<const Prior*>& priors) {
  const Eigen::VectorXd start = *q;
  PoseSolution solution = SolveOnce(target_in_world, q, priors);
  if (!(options_.outlier_distance_m > 0)) return solution;
  // Trimming: markers beyond outlier_distance_m are left out and the frame solved again from its start, until
  // none is (a marker alone on its joint's degrees of freedom drags them to a far target whatever the loss).
  std::vector<std::optional<Eigen::Vector3d>> targets = target_in_world;
  int dropped = 0;
  for (int round = 0; round < 3; ++round) {
    const std::vector<Eigen::Vector3d> x = ModelMarkerPositions(model_, *q);
    int far = 0;
    for (int i = 0; i < model_.NumMarkers(); ++i)
      if (targets[i] && (x[i] - *targets[i]).norm() > options_.outlier_distance_m) targets[i].reset(), ++far;
    if (far == 0) break;
    dropped += far;
    *q = start;
    const int iterations = solution.iterations;
    solution = SolveOnce(targets, q, priors);
    solution.iterations += iterations;
  }
  solution.num_dropped = dropped;
  return solution;
}

PoseSolution PoseSolver::SolveOnce(const std::vector<std::optional<Eigen::Vector3d>>& target_in_world,
                                   Eigen::VectorXd* q, const std::vector<const Prior*>& priors) {
  const KinematicModel& model = model_;
  if (static_cast<int>(target_in_world.size()) != model.NumMarkers())
    throw std::invalid_argument("PoseSolver::Solve: one target per marker expected");
  if (q->size() != model.nq()) throw std::invalid_argument("PoseSolver::Solve: q has the wrong size");
  for (const Prior* p : priors)
    if (p->q.size() != model.nq() || p->sd.size() != model.nv())
      throw std::invalid_argument(
          "PoseSolver::Solve: a prior needs a configuration and one SD per tangent entry");
  const int nv = model.nv();
  const double c_sq = options_.robust_scale_m > 0 ? options_.robust_scale_m * options_.robust_scale_m : 0;
  std::vector<Eigen::VectorXd> prior_weight;  // (sigma / sd)^2 per tangent entry, per prior.
  for (const Prior* p : priors) {
    prior_weight.push_back((options_.prior_sigma_m / p->sd.array()).square().matrix());
    for (int k = 0; k < nv; ++k)
      if (!std::isfinite(prior_weight.back()[k])) prior_weight.back()[k] = 0;
  }
  auto cost_at = [&](const Eigen::VectorXd& x, std::vector<Eigen::Vector3d>* residuals) {
    const std::vector<Eigen::Vector3d> markers = ModelMarkerPositions(model, x);
    double cost = 0;
    for (int i = 0; i < model.NumMarkers(); ++i) {
      if (!target_in_world[i]) continue;
      const Eigen::Vector3d r = markers[i] - *target_in_world[i];
      if (residuals) (*residuals)[i] = r;
      const double s = r.squaredNorm();
      cost += model.marker(i).weight * (c_sq > 0 ? c_sq * std::log1p(s / c_sq) : s);
    }
    for (std::size_t p = 0; p < priors.size(); ++p)
      cost += (prior_weight[p].array() * Difference(model, priors[p]->q, x).array().square()).sum();
    return cost;
  };

  PoseSolution solution;
  for (const auto& t : target_in_world) solution.num_targets += t.has_value();
  std::vector<Eigen::Vector3d> residual(model.NumMarkers(), Eigen::Vector3d::Zero());
  double cost = cost_at(*q, &residual);
  double lambda = options_.initial_damping;
  Eigen::MatrixXd hessian(nv, nv);
  Eigen::VectorXd gradient(nv);
  Twists twists;
  std::vector<int> columns;
  Eigen::Matrix<double, 3, Eigen::Dynamic> jacobian(3, nv);
  for (int iteration = 0; iteration < options_.max_iterations && solution.num_targets > 0; ++iteration) {
    solution.iterations = iteration + 1;
    const std::vector<Rigid3d> world_from_segment = SegmentPosesInWorld(model, *q);
    ComputeTwists(model, *q, world_from_segment, &twists);
    hessian.setZero();
    gradient.setZero();
    for (int i = 0; i < model.NumMarkers(); ++i) {
      if (!target_in_world[i]) continue;
      const Eigen::Vector3d x = *target_in_world[i] + residual[i];
      const double w = model.marker(i).weight / (c_sq > 0 ? 1 + residual[i].squaredNorm() / c_sq : 1.0);
      columns.clear();
      for (const int j : chain_of_marker_[i]) {
        const int iv = model.TangentOffset(j);
        for (int k = 0; k < TangentSize(model.joint(j)); ++k) {
          jacobian.col(columns.size()) =
              twists.angular[iv + k].cross(x - twists.origin[j]) + twists.linear[iv + k];
          columns.push_back(iv + k);
        }
      }
      const int n = static_cast<int>(columns.size());
      for (int a = 0; a < n; ++a) {
        const Eigen::Vector3d ja = jacobian.col(a);
        gradient[columns[a]] += w * ja.dot(residual[i]);
        for (int b = 0; b < a; ++b) {
          const double h = w * ja.dot(jacobian.col(b));
          hessian(columns[a], columns[b]) += h;
          hessian(columns[b], columns[a]) += h;
        }
        hessian(columns[a], columns[a]) += w * ja.squaredNorm();
      }
    }
    for (std::size_t p = 0; p < priors.size(); ++p) {
      hessian.diagonal() += prior_weight[p];
      gradient += prior_weight[p].cwiseProduct(Difference(model, priors[p]->q, *q));
    }
    // Levenberg-Marquardt: damp until the step lowers the cost.
    bool accepted = false;
    for (int attempt = 0; attempt < 10 && !accepted; ++attempt) {
      Eigen::MatrixXd damped = hessian;
      damped.diagonal() += lambda * (hessian.diagonal().array() + 1e-9).matrix();
      const Eigen::VectorXd delta = -damped.ldlt().solve(gradient);
      Eigen::VectorXd candidate = Integrate(model, *q, delta);
      Normalize(model, &candidate);
      ClampToLimits(model, &candidate);
      std::vector<Eigen::Vector3d> candidate_residual(model.NumMarkers(), Eigen::Vector3d::Zero());
      const double candidate_cost = cost_at(candidate, &candidate_residual);
      if (candidate_cost <= cost) {
        accepted = true;
        if (cost - candidate_cost <= options_.cost_tolerance * cost) solution.converged = true;
        *q = candidate;
        residual = candidate_residual;
        cost = candidate_cost;
        lambda = std::max(lambda / 3, 1e-9);
        if (delta.lpNorm<Eigen::Infinity>() < options_.step_tolerance) solution.converged = true;
      } else {
        lambda *= 4;
      }
    }
    if (!accepted) solution.converged = true;  // No step lowers the cost: at a minimum, to rounding.
    if (solution.converged) break;
  }
  double sum_sq = 0;
  for (int i = 0; i < model.NumMarkers(); ++i) {
    if (!target_in_world[i]) continue;
    const double e = residual[i].norm();
    sum_sq += e * e;
    if (options_.robust_scale_m > 0 && e > 3 * options_.robust_scale_m) ++solution.num_outliers;
    if (e > solution.max_m) solution.max_m = e, solution.worst_marker = i;
  }
  solution.rms_m = solution.num_targets ? std::sqrt(sum_sq / solution.num_targets) : 0;
  solution.cost = cost;
  return solution;
}

}  // namespace mocap
