// reconstruct/model_pose_fit.cc — one Ceres residual per marker over the joints of its chain (see the header).
#include "reconstruct/model_pose_fit.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <ceres/ceres.h>

#include "core/configuration.h"
#include "core/forward_kinematics.h"
#include "core/rigid3.h"

namespace mocap {

namespace {

constexpr int kStride = 4;

// The joints from the root to `segment`, root first.
std::vector<int> ChainTo(const KinematicModel& model, int segment) {
  std::vector<int> chain;
  for (int j = segment; j >= 0; j = model.joint(j).parent) chain.insert(chain.begin(), j);
  return chain;
}

// x_i(q0 ⊕ v, s) - target for one marker; parameters: v, then the scales when fitted.
struct MarkerResidual {
  const KinematicModel* model;
  const Eigen::VectorXd* q0;
  const std::vector<double>* fixed_scale;  // Used when scales are not fitted.
  int marker;
  Eigen::Vector3d target;
  std::vector<int> chain;
  bool fit_scales;

  template <typename T>
  bool operator()(T const* const* parameters, T* residual) const {
    using Vector3 = Eigen::Matrix<T, 3, 1>;
    const T* v = parameters[0];
    auto scale = [&](int j) { return fit_scales ? parameters[1][j] : T((*fixed_scale)[j]); };
    Rigid3<T> world_from_segment;
    for (const int j : chain) {
      const Joint& joint = model->joint(j);
      const int iq = model->ConfigurationOffset(j);
      T q0_joint[7], q_joint[7];
      for (int k = 0; k < ConfigurationSize(joint.type); ++k) q0_joint[k] = T((*q0)[iq + k]);
      IntegrateJoint(joint.type, q0_joint, v + model->TangentOffset(j), q_joint);
      const Vector3 offset = joint.parent < 0
                                 ? Vector3(joint.offset_in_parent.cast<T>())
                                 : Vector3(joint.offset_in_parent.cast<T>() * scale(joint.parent));
      const Rigid3<T> parent_from_joint = ParentFromJoint<T>(joint, offset, q_joint);
      world_from_segment = joint.parent < 0 ? parent_from_joint : world_from_segment * parent_from_joint;
    }
    const Marker& m = model->marker(marker);
    const Vector3 x = world_from_segment * Vector3(m.offset_in_segment.cast<T>() * scale(m.segment));
    for (int k = 0; k < 3; ++k) residual[k] = x[k] - T(target[k]);
    return true;
  }
};

// residual_k = weight_k * (x_k - center_k) over one parameter block.
class BlockPrior : public ceres::CostFunction {
 public:
  BlockPrior(Eigen::VectorXd center, Eigen::VectorXd weight)
      : center_(std::move(center)), weight_(std::move(weight)) {
    set_num_residuals(static_cast<int>(center_.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(center_.size()));
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int n = static_cast<int>(center_.size());
    for (int k = 0; k < n; ++k) residuals[k] = weight_[k] * (parameters[0][k] - center_[k]);
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> j(jacobians[0], n,
                                                                                           n);
      j.setZero();
      j.diagonal() = weight_;
    }
    return true;
  }

 private:
  Eigen::VectorXd center_, weight_;
};

}  // namespace

void ModelPoseFitOptions::Check() const {
  auto positive = [](double x, const char* name) {
    if (!(x > 0) || !std::isfinite(x))
      throw std::invalid_argument(std::string("ModelPoseFitOptions.") + name + " must be positive");
  };
  positive(robust_scale_m, "robust_scale_m");
  positive(marker_sd_m, "marker_sd_m");
  positive(pose_prior_sd_rad, "pose_prior_sd_rad");
  positive(scale_prior_sd, "scale_prior_sd");
  if (max_iterations < 1)
    throw std::invalid_argument("ModelPoseFitOptions.max_iterations must be at least 1");
}

KinematicModel ScaledModel(const KinematicModel& model, const std::vector<double>& segment_scale) {
  if (static_cast<int>(segment_scale.size()) != model.NumJoints())
    throw std::invalid_argument("ScaledModel: one scale per joint expected");
  for (double s : segment_scale)
    if (!(s > 0) || !std::isfinite(s)) throw std::invalid_argument("ScaledModel: scales must be positive");
  std::vector<Joint> joints = model.joints();
  for (Joint& joint : joints) {
    if (joint.parent >= 0) joint.offset_in_parent *= segment_scale[joint.parent];
  }
  for (int j = 0; j < model.NumJoints(); ++j) {
    if (!joints[j].capsule) continue;
    joints[j].capsule->from_in_segment *= segment_scale[j];
    joints[j].capsule->to_in_segment *= segment_scale[j];
  }
  std::vector<Marker> markers = model.markers();
  for (Marker& m : markers) m.offset_in_segment *= segment_scale[m.segment];
  return KinematicModel(model.Name(), std::move(joints), std::move(markers));
}

std::vector<Eigen::Vector3d> ScaledMarkerPositions(const KinematicModel& model, const Eigen::VectorXd& q,
                                                   const std::vector<double>& segment_scale) {
  if (segment_scale.empty()) return MarkerPositionsInWorld(model, SegmentPosesInWorld(model, q));
  const KinematicModel scaled = ScaledModel(model, segment_scale);
  return MarkerPositionsInWorld(scaled, SegmentPosesInWorld(scaled, q));
}

ModelPoseFit FitModelPose(const KinematicModel& model,
                          const std::vector<std::optional<Eigen::Vector3d>>& target_in_world,
                          const Eigen::VectorXd& initial_q, const std::vector<double>& initial_scale,
                          const ModelPoseFitOptions& options) {
  options.Check();
  if (static_cast<int>(target_in_world.size()) != model.NumMarkers())
    throw std::invalid_argument("FitModelPose: one target per marker expected");
  if (initial_q.size() != model.nq())
    throw std::invalid_argument("FitModelPose: initial_q has the wrong size");
  if (!initial_scale.empty() && static_cast<int>(initial_scale.size()) != model.NumJoints())
    throw std::invalid_argument("FitModelPose: initial_scale must be empty or one per joint");
  const std::vector<double> scale0 =
      initial_scale.empty() ? std::vector<double>(model.NumJoints(), 1.0) : initial_scale;

  ModelPoseFit fit;
  fit.q = initial_q;
  fit.segment_scale = scale0;
  for (const auto& t : target_in_world) fit.num_targets += t.has_value();
  if (fit.num_targets >= 3) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv());
    std::vector<double> scale = scale0;
    ceres::Problem::Options problem_options;
    ceres::Problem problem(problem_options);
    for (int i = 0; i < model.NumMarkers(); ++i) {
      if (!target_in_world[i]) continue;
      auto* functor = new MarkerResidual{&model,
                                         &initial_q,
                                         &scale0,
                                         i,
                                         *target_in_world[i],
                                         ChainTo(model, model.marker(i).segment),
                                         options.fit_segment_scales};
      auto* cost = new ceres::DynamicAutoDiffCostFunction<MarkerResidual, kStride>(functor);
      cost->AddParameterBlock(model.nv());
      std::vector<double*> blocks = {v.data()};
      if (options.fit_segment_scales) {
        cost->AddParameterBlock(model.NumJoints());
        blocks.push_back(scale.data());
      }
      cost->SetNumResiduals(3);
      problem.AddResidualBlock(cost, new ceres::CauchyLoss(options.robust_scale_m), blocks);
    }
    // Pose prior on every tangent entry but the root's.
    Eigen::VectorXd pose_weight =
        Eigen::VectorXd::Constant(model.nv(), options.marker_sd_m / options.pose_prior_sd_rad);
    pose_weight.head(TangentSize(model.joint(0).type)).setZero();
    problem.AddResidualBlock(new BlockPrior(Eigen::VectorXd::Zero(model.nv()), pose_weight), nullptr,
                             v.data());
    if (options.fit_segment_scales) {
      Eigen::VectorXd center(model.NumJoints()), weight(model.NumJoints());
      for (int j = 0; j < model.NumJoints(); ++j) {
        center[j] = scale0[j];
        weight[j] = options.marker_sd_m / (options.scale_prior_sd * scale0[j]);
      }
      problem.AddResidualBlock(new BlockPrior(center, weight), nullptr, scale.data());
      for (int j = 0; j < model.NumJoints(); ++j)
        problem.SetParameterLowerBound(scale.data(), j, 0.5 * scale0[j]);
    }
    ceres::Solver::Options solver_options;
    solver_options.linear_solver_type = ceres::DENSE_QR;
    solver_options.max_num_iterations = options.max_iterations;
    solver_options.num_threads = 1;
    solver_options.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    fit.q = Integrate(model, initial_q, v);
    Normalize(model, &fit.q);
    fit.segment_scale = scale;
  }
  const std::vector<Eigen::Vector3d> x = ScaledMarkerPositions(model, fit.q, fit.segment_scale);
  fit.distance_m.assign(model.NumMarkers(), std::numeric_limits<double>::quiet_NaN());
  double sum_sq = 0;
  for (int i = 0; i < model.NumMarkers(); ++i) {
    if (!target_in_world[i]) continue;
    fit.distance_m[i] = (x[i] - *target_in_world[i]).norm();
    sum_sq += fit.distance_m[i] * fit.distance_m[i];
  }
  fit.rms_m = fit.num_targets ? std::sqrt(sum_sq / fit.num_targets) : 0;
  return fit;
}

}  // namespace mocap
