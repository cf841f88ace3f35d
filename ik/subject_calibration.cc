// ik/subject_calibration.cc — one Ceres problem over the sampled frames' poses and the subject's offsets
// (see the header).
#include "ik/subject_calibration.h"

#include <algorithm>
#include <cmath>
#include <future>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <ceres/ceres.h>

#include "core/configuration.h"
#include "core/error.h"
#include "core/forward_kinematics.h"
#include "core/motion.h"
#include "core/stopwatch.h"
#include "ik/inverse_kinematics.h"
#include "ik/pose_solver.h"

namespace mocap {

namespace {

constexpr int kStride = 4;

// residual = sqrt(weight) * (x_i(q_f; s, d, e_i) - target).
struct MarkerInFrame {
  const KinematicModel* model;
  std::vector<int> chain;  // Root first, joints with coordinates or not.
  int marker;
  Eigen::Vector3d target;
  double sqrt_weight;

  // Blocks: the q blocks of the chain's joints that have coordinates, then one scale per chain joint, then
  // one joint offset (3) per chain joint but the root, then the marker's offset (3).
  template <typename T>
  bool operator()(T const* const* p, T* residual) const {
    using Vector3 = Eigen::Matrix<T, 3, 1>;
    const int n = static_cast<int>(chain.size());
    int block = 0;
    std::vector<const T*> q_of(n, nullptr);
    for (int c = 0; c < n; ++c)
      if (ConfigurationSize(model->joint(chain[c])) > 0) q_of[c] = p[block++];
    const T* const* scale = p + block;             // scale[c][0]: the scale of chain joint c's segment.
    const T* const* joint_offset = p + block + n;  // joint_offset[c - 1]: chain joint c's offset change.
    const T* e = p[block + 2 * n - 1];
    Rigid3<T> world_from_segment;
    for (int c = 0; c < n; ++c) {
      const Joint& joint = model->joint(chain[c]);
      Vector3 offset = joint.offset_in_parent.cast<T>();
      if (c > 0) {
        const T* d = joint_offset[c - 1];
        offset = offset * scale[c - 1][0] + Vector3(d[0], d[1], d[2]);
      }
      const Rigid3<T> parent_from_joint = ParentFromJoint<T>(joint, offset, q_of[c]);
      world_from_segment = c == 0 ? parent_from_joint : world_from_segment * parent_from_joint;
    }
    const Marker& m = model->marker(marker);
    const Vector3 x =
        world_from_segment * (m.offset_in_segment.cast<T>() * scale[n - 1][0] + Vector3(e[0], e[1], e[2]));
    for (int k = 0; k < 3; ++k) residual[k] = T(sqrt_weight) * (x[k] - T(target[k]));
    return true;
  }
};

// residual_k = weight_k * (x_k - center_k).
class Prior : public ceres::CostFunction {
 public:
  Prior(Eigen::VectorXd center, Eigen::VectorXd weight)
      : center_(std::move(center)), weight_(std::move(weight)) {
    set_num_residuals(static_cast<int>(center_.size()));
    mutable_parameter_block_sizes()->assign(1, static_cast<int>(center_.size()));
  }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    const int n = static_cast<int>(center_.size());
    for (int k = 0; k < n; ++k) residuals[k] = weight_[k] * (x[0][k] - center_[k]);
    if (jacobians && jacobians[0]) {
      std::fill(jacobians[0], jacobians[0] + n * n, 0.0);
      for (int k = 0; k < n; ++k) jacobians[0][k * n + k] = weight_[k];
    }
    return true;
  }

 private:
  Eigen::VectorXd center_, weight_;
};

// residual = weight * (q_j ⊖ centre) for one joint's block (core/configuration.h's tangent); any joint but
// a free one (at most 6 coordinates).
class PosturePrior : public ceres::CostFunction {
 public:
  PosturePrior(const Joint& joint, const double* centre, Eigen::VectorXd weight)
      : joint_(joint), weight_(std::move(weight)) {
    std::copy(centre, centre + ConfigurationSize(joint_), centre_);
    set_num_residuals(TangentSize(joint_));
    mutable_parameter_block_sizes()->assign(1, ConfigurationSize(joint_));
  }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    using J = ceres::Jet<double, kMaxSize>;
    const int nq = ConfigurationSize(joint_), nv = TangentSize(joint_);
    J q[kMaxSize], centre[kMaxSize], v[kMaxSize];
    for (int k = 0; k < nq; ++k) q[k] = J(x[0][k], k);
    for (int k = 0; k < nq; ++k) centre[k] = J(centre_[k]);
    DifferenceJoint(joint_, centre, q, v);
    for (int k = 0; k < nv; ++k) {
      residuals[k] = weight_[k] * v[k].a;
      if (jacobians && jacobians[0])
        for (int a = 0; a < nq; ++a) jacobians[0][k * nq + a] = weight_[k] * v[k].v[a];
    }
    return true;
  }

 private:
  static constexpr int kMaxSize = 6;
  Joint joint_;
  double centre_[kMaxSize] = {0, 0, 0, 0, 0, 0};
  Eigen::VectorXd weight_;
};

// The configuration of the model's static posture (every joint's static_rotation; the root at rest).
Eigen::VectorXd StaticPosture(const KinematicModel& model) {
  bool any = false;
  for (const Joint& joint : model.joints())
    any = any || !joint.static_rotation.isApprox(Eigen::Quaterniond::Identity(), 0);
  if (!any) return Neutral(model);
  Motion posture(model.JointNames(), 1, 1.0);
  for (int j = 1; j < model.NumJoints(); ++j) posture.LocalRotation(0, j) = model.joint(j).static_rotation;
  return ConfigurationFromMotionFrame(model, posture, 0).q;
}

double VerticalExtent(const std::vector<Eigen::Vector3d>& points) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Eigen::Vector3d& p : points) lo = std::min(lo, p.y()), hi = std::max(hi, p.y());
  return points.empty() ? 0 : hi - lo;
}

// The template with the lengths of each segment times its scale (the joint offsets in it but the root's, the
// markers on it).
KinematicModel Scaled(const KinematicModel& model, const std::vector<double>& scale) {
  std::vector<Joint> joints = model.joints();
  for (Joint& j : joints)
    if (j.parent >= 0) j.offset_in_parent *= scale[j.parent];
  std::vector<Marker> markers = model.markers();
  for (Marker& m : markers) m.offset_in_segment *= scale[m.segment];
  return KinematicModel(model.Name(), std::move(joints), std::move(markers));
}

std::vector<int> SampleFrames(const MarkerTrajectories& take, const std::vector<int>& take_marker,
                              int count) {
  std::vector<int> usable;
  for (int f = 0; f < take.NumFrames(); ++f) {
    int n = 0;
    for (int t : take_marker) n += t >= 0 && take.At(f, t).has_value();
    if (n >= 3) usable.push_back(f);
  }
  std::vector<int> frames;
  const int n = std::min<int>(count, usable.size());
  for (int k = 0; k < n; ++k) frames.push_back(usable[(2 * k + 1) * usable.size() / (2 * n)]);
  return frames;
}

}  // namespace

void SubjectCalibrationOptions::Check() const {
  if (static_frames < 1) throw std::invalid_argument("SubjectCalibrationOptions.static_frames must be >= 1");
  if (rom_frames < 0) throw std::invalid_argument("SubjectCalibrationOptions.rom_frames must be >= 0");
  if (!(static_pose_prior_fraction >= 0) || !(static_pose_prior_sd_rad > 0))
    throw std::invalid_argument(
        "SubjectCalibrationOptions: static_pose_prior_fraction must be >= 0, static_pose_prior_sd_rad > 0");
  for (const double x : {marker_noise_m, scale_prior_sd, joint_offset_prior_sd_m, marker_offset_prior_sd_m,
                         robust_scale_m, max_static_motion_m})
    if (!(x > 0) || !std::isfinite(x))
      throw std::invalid_argument(
          "SubjectCalibrationOptions: noise, prior SDs, robust scale and static motion must be positive");
  if (max_iterations < 1)
    throw std::invalid_argument("SubjectCalibrationOptions.max_iterations must be >= 1");
  for (const double x : segment_scale)
    if (!(x > 0) || !std::isfinite(x))
      throw std::invalid_argument("SubjectCalibrationOptions.segment_scale: scales must be positive");
}

std::string SubjectCalibrationSummary::BriefReport() const {
  std::ostringstream s;
  s << StageSummary::BriefReport("subject calibration") << "\n  " << num_static_frames << " static and "
    << num_rom_frames << " range-of-motion frames, marker RMS " << static_rms_m * 1e3 << " mm (static), "
    << rom_rms_m * 1e3 << " mm (range of motion), " << ceres_iterations << " iterations\n";
  return s.str();
}

SubjectCalibration CalibrateSubject(const KinematicModel& template_model,
                                    const MarkerTrajectories& static_trial, const MarkerTrajectories* rom,
                                    const SubjectCalibrationOptions& options,
                                    const std::string& static_name) {
  options.Check();
  const bool held = !options.segment_scale.empty();
  if (held && static_cast<int>(options.segment_scale.size()) != template_model.NumJoints())
    throw std::invalid_argument("SubjectCalibrationOptions: segment_scale has " +
                                std::to_string(options.segment_scale.size()) + " entries for " +
                                std::to_string(template_model.NumJoints()) + " joints");
  const Stopwatch stopwatch;
  SubjectCalibration out{template_model, {}};
  SubjectCalibrationSummary& summary = out.summary;
  const KinematicModel& model = template_model;
  const std::vector<int> static_marker = TakeMarkerOfModelMarker(model, static_trial);

  // The static trial must be static; its mean positions give the global scale.
  std::vector<std::string> moving;
  std::vector<Eigen::Vector3d> means;
  for (int i = 0; i < model.NumMarkers(); ++i) {
    if (static_marker[i] < 0) continue;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (int f = 0; f < static_trial.NumFrames(); ++f)
      if (const auto& s = static_trial.At(f, static_marker[i])) sum += s->position_in_world, ++n;
    if (n == 0) continue;
    const Eigen::Vector3d mean = sum / n;
    double sq = 0;
    for (int f = 0; f < static_trial.NumFrames(); ++f)
      if (const auto& s = static_trial.At(f, static_marker[i]))
        sq += (s->position_in_world - mean).squaredNorm();
    if (std::sqrt(sq / n) > options.max_static_motion_m) moving.push_back(model.marker(i).name);
    means.push_back(mean);
  }
  if (!moving.empty()) {
    std::string names;
    for (const std::string& m : moving) names += (names.empty() ? "" : ", ") + m;
    throw Error(static_name, "",
                "the subject moves: " + names + " move more than " +
                    std::to_string(std::lround(options.max_static_motion_m * 1e3)) +
                    " mm RMS about their mean");
  }
  const double template_extent = VerticalExtent(ModelMarkerPositions(model, Neutral(model)));
  const double s0 = template_extent > 0 && !means.empty() ? VerticalExtent(means) / template_extent : 1.0;

  // Sampled frames and their starting poses (IK with the s0-scaled template).
  struct Sampled {
    const MarkerTrajectories* take;
    std::vector<int> take_marker;
    int frame;
    bool is_static;
  };
  std::vector<Sampled> sampled;
  for (int f : SampleFrames(static_trial, static_marker, options.static_frames))
    sampled.push_back({&static_trial, static_marker, f, true});
  if (rom && options.rom_frames > 0) {
    const std::vector<int> rom_marker = TakeMarkerOfModelMarker(model, *rom);
    for (int f : SampleFrames(*rom, rom_marker, options.rom_frames))
      sampled.push_back({rom, rom_marker, f, false});
  }
  if (sampled.empty()) {
    summary.termination = Termination::kFailed;
    summary.message = "no frame of the static trial has three markers of the model";
    return out;
  }
  MarkerTrajectories frames(model.MarkerNames(), static_cast<int>(sampled.size()), 1.0);
  for (std::size_t k = 0; k < sampled.size(); ++k)
    for (int i = 0; i < model.NumMarkers(); ++i)
      if (sampled[k].take_marker[i] >= 0)
        if (const auto& s = sampled[k].take->At(sampled[k].frame, sampled[k].take_marker[i]))
          frames.Set(k, i, *s);
  // Starting poses: inverse kinematics of each whole take with the s0-scaled template, warm-started frame to
  // frame, so that a range of motion's far poses are reached by following the motion, not from rest.
  // With a range of motion, the static alone first: its subject starts the joint solve (the range of motion's
  // far poses are found with the subject's own marker places, not the template's, which a forearm rotated
  // by its markers' misplacement would otherwise keep).
  std::optional<SubjectCalibration> static_only;
  if (rom && options.rom_frames > 0) {
    static_only = CalibrateSubject(template_model, static_trial, nullptr, options, static_name);
    if (!static_only->summary.IsUsable()) static_only.reset();
  }
  // The joint solve from a start; with a range of motion, from both starts (the template's and the static
  // subject's), keeping the lower final cost: the objective decides, not the start.
  struct Solved {
    std::vector<Eigen::VectorXd> q;
    std::vector<double> s, d;
    std::vector<Eigen::Vector3d> e;
    ceres::Solver::Summary summary;
  };
  const int num_joints = model.NumJoints(), num_frames = static_cast<int>(sampled.size());
  auto solve_from = [&](bool from_static) {
    Solved solved;
    const std::vector<double> start_scale =
        held ? options.segment_scale : std::vector<double>(model.NumJoints(), s0);
    const KinematicModel scaled = from_static ? static_only->model : Scaled(model, start_scale);
    InverseKinematicsOptions ik_options;
    ik_options.num_threads = 1;
    ik_options.chunk_frames = 1 << 20;
    const InverseKinematics static_ik = SolveInverseKinematics(scaled, static_trial, ik_options);
    const InverseKinematics rom_ik = rom && options.rom_frames > 0
                                         ? SolveInverseKinematics(scaled, *rom, ik_options)
                                         : InverseKinematics{};
    std::vector<Eigen::VectorXd> start_q;
    for (const Sampled& x : sampled)
      start_q.push_back(x.is_static ? static_ik.q[x.frame] : rom_ik.q[x.frame]);

    // The problem.
    std::vector<Eigen::VectorXd> q = start_q;
    std::vector<double> s = start_scale, d(3 * num_joints, 0.0);
    std::vector<Eigen::Vector3d> e(model.NumMarkers(), Eigen::Vector3d::Zero());
    if (from_static) {  // The static solve's parameters, read back from its model.
      s = static_only->summary.segment_scale;
      for (int j = 1; j < num_joints; ++j)
        Eigen::Map<Eigen::Vector3d>(d.data() + 3 * j) =
            static_only->model.joint(j).offset_in_parent -
            model.joint(j).offset_in_parent * s[model.joint(j).parent];
      for (int i = 0; i < model.NumMarkers(); ++i)
        e[i] = static_only->model.marker(i).offset_in_segment -
               model.marker(i).offset_in_segment * s[model.marker(i).segment];
    }
    ceres::Problem problem;
    std::vector<std::vector<int>> chain_of_marker;
    for (const Marker& m : model.markers()) {
      std::vector<int> chain;
      for (int j = m.segment; j >= 0; j = model.joint(j).parent) chain.insert(chain.begin(), j);
      chain_of_marker.push_back(chain);
    }
    for (int k = 0; k < num_frames; ++k) {
      for (int i = 0; i < model.NumMarkers(); ++i) {
        const auto& target = frames.At(k, i);
        if (!target) continue;
        auto* functor = new MarkerInFrame{&model, chain_of_marker[i], i, target->position_in_world,
                                          std::sqrt(model.marker(i).weight)};
        auto* cost = new ceres::DynamicAutoDiffCostFunction<MarkerInFrame, kStride>(functor);
        std::vector<double*> blocks;
        for (const int j : chain_of_marker[i]) {
          const int nq = ConfigurationSize(model.joint(j));
          if (nq == 0) continue;
          cost->AddParameterBlock(nq);
          blocks.push_back(q[k].data() + model.ConfigurationOffset(j));
        }
        for (const int j : chain_of_marker[i]) {
          cost->AddParameterBlock(1);
          blocks.push_back(&s[j]);
        }
        for (std::size_t c = 1; c < chain_of_marker[i].size(); ++c) {
          cost->AddParameterBlock(3);
          blocks.push_back(d.data() + 3 * chain_of_marker[i][c]);
        }
        cost->AddParameterBlock(3);
        blocks.push_back(e[i].data());
        cost->SetNumResiduals(3);
        problem.AddResidualBlock(cost, new ceres::CauchyLoss(options.robust_scale_m), blocks);
      }
    }
    // Manifolds and limits of the pose blocks that entered the problem.
    for (int k = 0; k < num_frames; ++k)
      for (int j = 0; j < num_joints; ++j) {
        double* block = q[k].data() + model.ConfigurationOffset(j);
        const Joint& joint = model.joint(j);
        if (ConfigurationSize(joint) == 0 || !problem.HasParameterBlock(block)) continue;
        if (joint.type == JointType::kCoordinate) {
          // Locked coordinates stay at their defaults; clamped ones within their ranges.
          std::vector<int> locked;
          for (std::size_t a = 0; a < joint.coordinates.size(); ++a) {
            const Coordinate& c = joint.coordinates[a];
            if (c.locked) {
              block[a] = c.default_value;
              locked.push_back(static_cast<int>(a));
            } else if (c.clamped) {
              block[a] = std::clamp(block[a], c.range.first, c.range.second);
              problem.SetParameterLowerBound(block, static_cast<int>(a), c.range.first);
              problem.SetParameterUpperBound(block, static_cast<int>(a), c.range.second);
            }
          }
          if (locked.size() == joint.coordinates.size())
            problem.SetParameterBlockConstant(block);
          else if (!locked.empty())
            problem.SetManifold(
                block, new ceres::SubsetManifold(static_cast<int>(joint.coordinates.size()), locked));
        } else if (joint.type == JointType::kFree) {
          problem.SetManifold(
              block,
              new ceres::ProductManifold<ceres::EuclideanManifold<3>, ceres::EigenQuaternionManifold>());
        } else if (joint.type == JointType::kBall) {
          problem.SetManifold(block, new ceres::EigenQuaternionManifold());
        } else {
          for (std::size_t a = 0; a < joint.limits_rad.size(); ++a) {
            block[a] = std::clamp(block[a], joint.limits_rad[a].first, joint.limits_rad[a].second);
            problem.SetParameterLowerBound(block, static_cast<int>(a), joint.limits_rad[a].first);
            problem.SetParameterUpperBound(block, static_cast<int>(a), joint.limits_rad[a].second);
          }
        }
      }
    const double sigma = options.marker_noise_m;
    const Eigen::VectorXd posture = StaticPosture(model);
    for (int j = 0; j < num_joints; ++j) {
      if (held && problem.HasParameterBlock(&s[j])) {
        problem.SetParameterBlockConstant(&s[j]);
      } else if (problem.HasParameterBlock(&s[j])) {
        problem.AddResidualBlock(
            new Prior(Eigen::VectorXd::Constant(1, s0),
                      Eigen::VectorXd::Constant(1, sigma / (options.scale_prior_sd * s0))),
            nullptr, &s[j]);
        problem.SetParameterLowerBound(&s[j], 0, 0.3 * s0);
      }
      if (problem.HasParameterBlock(d.data() + 3 * j))
        problem.AddResidualBlock(
            new Prior(Eigen::VectorXd::Zero(3),
                      Eigen::VectorXd::Constant(3, sigma / options.joint_offset_prior_sd_m)),
            nullptr, d.data() + 3 * j);
    }
    for (int i = 0; i < model.NumMarkers(); ++i) {
      if (!problem.HasParameterBlock(e[i].data())) continue;
      Eigen::VectorXd weight(3);
      for (int k = 0; k < 3; ++k) {
        const double sd = model.marker(i).placement_sd_m[k];
        weight[k] = sigma / (sd > 0 ? sd : options.marker_offset_prior_sd_m);
      }
      problem.AddResidualBlock(new Prior(Eigen::VectorXd::Zero(3), weight), nullptr, e[i].data());
    }
    // The static posture: every non-root joint of a static frame near the model's static posture.
    if (options.static_pose_prior_fraction > 0) {
      for (int k = 0; k < num_frames; ++k) {
        if (!sampled[k].is_static) continue;
        for (int j = 1; j < num_joints; ++j) {
          const Joint& joint = model.joint(j);
          double* block = q[k].data() + model.ConfigurationOffset(j);
          if (ConfigurationSize(joint) == 0 || joint.type == JointType::kFree ||
              !problem.HasParameterBlock(block) || problem.IsParameterBlockConstant(block))
            continue;
          Eigen::VectorXd weight(TangentSize(joint));
          for (int a = 0; a < weight.size(); ++a) {
            double half_range = 0;
            if (joint.type == JointType::kCoordinate) {
              const Coordinate& c = joint.coordinates[a];
              // A translation or an unbounded coordinate: the default SD (radians or metres alike).
              if (c.kind == CoordinateKind::kRotational && c.range.second - c.range.first < 2 * M_PI)
                half_range = 0.5 * (c.range.second - c.range.first);
            } else if (static_cast<int>(joint.limits_rad.size()) > a) {
              half_range = 0.5 * (joint.limits_rad[a].second - joint.limits_rad[a].first);
            }
            const double sd = half_range > 0 ? options.static_pose_prior_fraction * half_range
                                             : options.static_pose_prior_sd_rad;
            weight[a] = sigma / sd;
          }
          problem.AddResidualBlock(
              new PosturePrior(joint, posture.data() + model.ConfigurationOffset(j), weight), nullptr, block);
        }
      }
    }
    ceres::Solver::Options solver_options;
    solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
    solver_options.max_num_iterations = options.max_iterations;
    // The priors are what pins the directions the markers cannot see (a joint centre no motion turns about):
    // their pull is weak, so the solve must not stop on a small relative decrease of the whole cost.
    solver_options.function_tolerance = 1e-12;
    solver_options.parameter_tolerance = 1e-12;
    solver_options.num_threads = 1;  // Deterministic.
    solver_options.logging_type = ceres::SILENT;
    ceres::Solve(solver_options, &problem, &solved.summary);
    solved.q = q;
    solved.s = s;
    solved.d = d;
    solved.e = e;
    return solved;
  };
  // The two starts are independent problems, each solved on one thread: side by side, the result is the
  // same as one after the other.
  std::future<Solved> from_static;
  if (static_only) from_static = std::async(std::launch::async, solve_from, true);
  Solved best = solve_from(false);
  if (static_only) {
    Solved other = from_static.get();
    if (other.summary.IsSolutionUsable() && other.summary.final_cost < best.summary.final_cost)
      best = std::move(other);
  }
  std::vector<Eigen::VectorXd>& q = best.q;
  std::vector<double>& s = best.s;
  std::vector<double>& d = best.d;
  std::vector<Eigen::Vector3d>& e = best.e;
  const ceres::Solver::Summary& ceres_summary = best.summary;
  summary.ceres_iterations = static_cast<int>(ceres_summary.iterations.size());

  // The calibrated model.
  std::vector<Joint> joints = model.joints();
  for (int j = 0; j < num_joints; ++j) {
    if (joints[j].parent >= 0)
      joints[j].offset_in_parent = joints[j].offset_in_parent * s[joints[j].parent] +
                                   Eigen::Vector3d(d[3 * j], d[3 * j + 1], d[3 * j + 2]);
    if (joints[j].capsule) {
      joints[j].capsule->from_in_segment *= s[j];
      joints[j].capsule->to_in_segment *= s[j];
    }
  }
  std::vector<Marker> markers = model.markers();
  for (int i = 0; i < model.NumMarkers(); ++i)
    markers[i].offset_in_segment = markers[i].offset_in_segment * s[markers[i].segment] + e[i];
  out.model = KinematicModel(model.Name(), std::move(joints), std::move(markers));

  // Figures.
  summary.segment_scale = s;
  for (int j = 0; j < num_joints; ++j)
    summary.joint_offset_moved_m.push_back(Eigen::Vector3d(d[3 * j], d[3 * j + 1], d[3 * j + 2]).norm());
  summary.markers.resize(model.NumMarkers());
  double static_sq = 0, rom_sq = 0;
  long long static_n = 0, rom_n = 0;
  for (int k = 0; k < num_frames; ++k) {
    Normalize(out.model, &q[k]);
    const std::vector<Eigen::Vector3d> x = ModelMarkerPositions(out.model, q[k]);
    for (int i = 0; i < model.NumMarkers(); ++i) {
      const auto& target = frames.At(k, i);
      if (!target) continue;
      const double sq = (x[i] - target->position_in_world).squaredNorm();
      if (sampled[k].is_static) {
        static_sq += sq, ++static_n;
        summary.markers[i].rms_m += sq;
        ++summary.markers[i].frames;
      } else {
        rom_sq += sq, ++rom_n;
      }
    }
  }
  for (int i = 0; i < model.NumMarkers(); ++i) {
    MarkerCalibrationFigures& m = summary.markers[i];
    m.name = model.marker(i).name;
    m.rms_m = m.frames ? std::sqrt(m.rms_m / m.frames) : 0;
    m.offset_moved_m = e[i].norm();
  }
  summary.static_rms_m = static_n ? std::sqrt(static_sq / static_n) : 0;
  summary.rom_rms_m = rom_n ? std::sqrt(rom_sq / rom_n) : 0;
  summary.num_static_frames = static_cast<int>(
      std::count_if(sampled.begin(), sampled.end(), [](const Sampled& x) { return x.is_static; }));
  summary.num_rom_frames = num_frames - summary.num_static_frames;
  for (int i = 0; i < model.NumMarkers(); ++i)
    if (static_marker[i] < 0)
      summary.warnings.push_back("marker " + model.marker(i).name +
                                 " is not in the static trial: its offset is the template's, scaled");
  summary.termination = ceres_summary.termination_type == ceres::CONVERGENCE ? Termination::kConverged
                        : ceres_summary.IsSolutionUsable()                   ? Termination::kNoConvergence
                                                                             : Termination::kFailed;
  if (summary.termination != Termination::kConverged) summary.message = ceres_summary.message;
  summary.elapsed_s = stopwatch.ElapsedS();
  return out;
}

}  // namespace mocap
