// ik/inverse_kinematics.cc — chunks of warm-started frames, in parallel (see the header).
#include "ik/inverse_kinematics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "core/configuration.h"
#include "core/parallel.h"
#include "core/stopwatch.h"

namespace mocap {

void InverseKinematicsOptions::Check() const {
  solver.Check();
  if (init_iterations < 1)
    throw std::invalid_argument("InverseKinematicsOptions.init_iterations must be >= 1");
  if (!(smoothness_sd_rad >= 0) || !(smoothness_sd_m >= 0) || !(rest_prior_sd_rad >= 0))
    throw std::invalid_argument("InverseKinematicsOptions: smoothness SDs must be >= 0");
  if (reinitialise_outliers < 0)
    throw std::invalid_argument("InverseKinematicsOptions.reinitialise_outliers must be >= 0");
  if (chunk_frames < 1) throw std::invalid_argument("InverseKinematicsOptions.chunk_frames must be >= 1");
  if (num_threads < 0) throw std::invalid_argument("InverseKinematicsOptions.num_threads must be >= 0");
}

std::string InverseKinematicsSummary::BriefReport() const {
  std::ostringstream s;
  s << StageSummary::BriefReport("inverse kinematics") << "\n  " << num_solved << " of " << num_frames
    << " frames solved, marker RMS " << rms_m * 1e3 << " mm, max " << max_m * 1e3 << " mm, "
    << mean_iterations << " iterations per frame, " << num_reinitialised << " re-initialised\n";
  return s.str();
}

std::vector<int> TakeMarkerOfModelMarker(const KinematicModel& model, const MarkerTrajectories& markers) {
  std::vector<int> index(model.NumMarkers(), -1);
  for (int i = 0; i < model.NumMarkers(); ++i)
    if (const auto t = markers.IndexOf(model.marker(i).name)) index[i] = *t;
  return index;
}

std::optional<Eigen::VectorXd> InitialPose(const KinematicModel& model,
                                           const std::vector<std::optional<Eigen::Vector3d>>& targets,
                                           bool* root_fallback) {
  Eigen::VectorXd q = Neutral(model);
  const std::vector<Eigen::Vector3d> rest = ModelMarkerPositions(model, q);
  auto fit = [&](bool root_only) -> std::optional<Eigen::Matrix4d> {
    std::vector<int> used;
    for (int i = 0; i < model.NumMarkers(); ++i)
      if (targets[i] && (!root_only || model.marker(i).segment == 0)) used.push_back(i);
    if (used.size() < 3) return std::nullopt;
    // Dynamic rows: Eigen::umeyama on 3 x N blocks trips a GCC 12 -Warray-bounds false positive.
    Eigen::MatrixXd from(3, used.size()), to(3, used.size());
    for (std::size_t k = 0; k < used.size(); ++k) {
      from.col(k) = rest[used[k]];
      to.col(k) = *targets[used[k]];
    }
    return Eigen::Matrix4d(Eigen::umeyama(from, to, false));
  };
  std::optional<Eigen::Matrix4d> world_from_rest = fit(true);
  *root_fallback = !world_from_rest;
  if (!world_from_rest) world_from_rest = fit(false);
  if (!world_from_rest || model.joint(0).type != JointType::kFree)
    return world_from_rest ? std::optional(q) : std::nullopt;
  // Neutral has the root at the origin with the identity rotation: the fit is the root's pose.
  const Eigen::Matrix3d rotation = world_from_rest->topLeftCorner<3, 3>();
  const Eigen::Quaterniond root_rotation =
      model.joint(0).rest_rotation.conjugate() * Eigen::Quaterniond(rotation) * model.joint(0).rest_rotation;
  const int iq = model.ConfigurationOffset(0);
  q.segment<3>(iq) = world_from_rest->topRightCorner<3, 1>();
  q.segment<4>(iq + 3) = root_rotation.normalized().coeffs();
  return q;
}

InverseKinematics SolveInverseKinematics(const KinematicModel& model, const MarkerTrajectories& markers,
                                         const InverseKinematicsOptions& options) {
  options.Check();
  const Stopwatch stopwatch;
  InverseKinematics out;
  InverseKinematicsSummary& summary = out.summary;
  const int num_frames = markers.NumFrames();
  summary.num_frames = num_frames;
  const std::vector<int> take_marker = TakeMarkerOfModelMarker(model, markers);
  for (int i = 0; i < model.NumMarkers(); ++i)
    if (take_marker[i] < 0) summary.markers_missing.push_back(model.marker(i).name);
  for (const std::string& name : markers.MarkerNames())
    if (!model.MarkerIndex(name)) ++summary.num_unused_take_markers;
  out.q.assign(num_frames, Neutral(model));
  out.frames.assign(num_frames, {});
  std::vector<char> root_fallback(num_frames, 0);

  // Samples that jump off both sides' extrapolations.
  std::vector<char> jump(static_cast<std::size_t>(num_frames) * model.NumMarkers(), 0);
  if (options.max_marker_jump_m > 0) {
    for (int i = 0; i < model.NumMarkers(); ++i) {
      if (take_marker[i] < 0) continue;
      auto at = [&](int f) -> const std::optional<MarkerSample>& { return markers.At(f, take_marker[i]); };
      for (int f = 2; f + 2 < num_frames; ++f) {
        if (!at(f) || !at(f - 1) || !at(f - 2) || !at(f + 1) || !at(f + 2)) continue;
        const Eigen::Vector3d& x = at(f)->position_in_world;
        const Eigen::Vector3d before = 2 * at(f - 1)->position_in_world - at(f - 2)->position_in_world;
        const Eigen::Vector3d after = 2 * at(f + 1)->position_in_world - at(f + 2)->position_in_world;
        if ((x - before).norm() > options.max_marker_jump_m &&
            (x - after).norm() > options.max_marker_jump_m) {
          jump[static_cast<std::size_t>(f) * model.NumMarkers() + i] = 1;
          ++summary.num_jumps_left_out;
        }
      }
    }
  }
  auto targets_of = [&](int f) {
    std::vector<std::optional<Eigen::Vector3d>> targets(model.NumMarkers());
    for (int i = 0; i < model.NumMarkers(); ++i)
      if (take_marker[i] >= 0 && !jump[static_cast<std::size_t>(f) * model.NumMarkers() + i])
        if (const auto& s = markers.At(f, take_marker[i])) targets[i] = s->position_in_world;
    return targets;
  };
  Eigen::VectorXd smooth_sd(model.nv());  // The smoothness prior's SDs: angular and linear entries.
  for (int j = 0; j < model.NumJoints(); ++j) {
    const int iv = model.TangentOffset(j), n = TangentSize(model.joint(j));
    for (int k = 0; k < n; ++k) {
      const Joint& joint = model.joint(j);
      const bool linear = (joint.type == JointType::kFree && k < 3) ||
                          (joint.type == JointType::kCoordinate &&
                           joint.coordinates[k].kind == CoordinateKind::kTranslational);
      const double sd = linear ? options.smoothness_sd_m : options.smoothness_sd_rad;
      smooth_sd[iv + k] = sd > 0 ? sd : std::numeric_limits<double>::infinity();
    }
  }
  const bool smooth = options.smoothness_sd_rad > 0 || options.smoothness_sd_m > 0;
  PoseSolver::Prior rest{Neutral(model), Eigen::VectorXd::Constant(model.nv(), options.rest_prior_sd_rad)};
  rest.sd.head(TangentSize(model.joint(0))).setConstant(std::numeric_limits<double>::infinity());
  const bool use_rest = options.rest_prior_sd_rad > 0;
  // The model's coordinate tasks (OpenSim's IKCoordinateTask): w (q_c - value)^2, a prior of SD sigma / sqrt(w)
  // in the solver's units.
  PoseSolver::Prior tasks{Neutral(model),
                          Eigen::VectorXd::Constant(model.nv(), std::numeric_limits<double>::infinity())};
  bool use_tasks = false;
  for (const CoordinateTask& task : model.coordinate_tasks()) {
    const auto ref = model.FindCoordinate(task.coordinate);
    if (!ref || !(task.weight > 0)) continue;
    if (task.target == CoordinateTask::Target::kFromFile) {
      summary.warnings.push_back("coordinate task " + task.coordinate +
                                 " reads its target from a file: not applied");
      continue;
    }
    const Coordinate& c = model.joint(ref->joint).coordinates[ref->index];
    tasks.q[ref->q_index] =
        task.target == CoordinateTask::Target::kManualValue ? task.value : c.default_value;
    tasks.sd[model.TangentOffset(ref->joint) + ref->index] =
        options.solver.prior_sigma_m / std::sqrt(task.weight);
    use_tasks = true;
  }

  auto solve_chunk = [&](int chunk) {
    PoseSolverOptions init_options = options.solver;
    init_options.max_iterations = options.init_iterations;
    // From rest the first steps are damped and lower the cost little: only the step size may stop them.
    init_options.cost_tolerance = 0;
    PoseSolver solver(model, options.solver), init_solver(model, init_options);
    const int first = chunk * options.chunk_frames, last = std::min(num_frames, first + options.chunk_frames);
    std::optional<Eigen::VectorXd> previous;
    for (int f = first; f < last; ++f) {
      const std::vector<std::optional<Eigen::Vector3d>> targets = targets_of(f);
      FrameIkFigures& figures = out.frames[f];
      int num_targets = 0;
      for (const auto& t : targets) num_targets += t.has_value();
      figures.num_targets = num_targets;
      if (num_targets < 3) {
        if (previous) out.q[f] = *previous;
        continue;
      }
      bool fallback = false;
      auto from_initial = [&]() -> std::optional<std::pair<Eigen::VectorXd, PoseSolution>> {
        std::optional<Eigen::VectorXd> q = InitialPose(model, targets, &fallback);
        if (!q) return std::nullopt;
        std::vector<const PoseSolver::Prior*> init_priors;
        if (use_rest) init_priors.push_back(&rest);
        if (use_tasks) init_priors.push_back(&tasks);
        const PoseSolution s = init_solver.Solve(targets, &*q, init_priors);
        return std::pair(*q, s);
      };
      Eigen::VectorXd q;
      PoseSolution s;
      if (previous) {
        q = *previous;
        const PoseSolver::Prior toward_previous{*previous, smooth_sd};
        std::vector<const PoseSolver::Prior*> priors;
        if (smooth) priors.push_back(&toward_previous);
        if (use_rest) priors.push_back(&rest);
        if (use_tasks) priors.push_back(&tasks);
        s = solver.Solve(targets, &q, priors);
        if (s.num_outliers > options.reinitialise_outliers) {
          if (auto again = from_initial(); again && again->second.cost < s.cost) {
            q = again->first;
            s = again->second;
            figures.reinitialised = true;
          }
        }
      } else {
        auto initial = from_initial();
        if (!initial) continue;
        q = initial->first;
        s = initial->second;
      }
      root_fallback[f] = fallback;
      out.q[f] = q;
      previous = q;
      figures.solved = true;
      figures.rms_m = s.rms_m;
      figures.max_m = s.max_m;
      figures.worst_marker = s.worst_marker;
      figures.iterations = s.iterations;
      figures.num_dropped = s.num_dropped;
    }
  };
  const int num_chunks = (num_frames + options.chunk_frames - 1) / options.chunk_frames;
  ParallelFor(0, num_chunks, solve_chunk, options.num_threads);

  out.motion = Motion(model.JointNames(), num_frames, markers.FrameRateHz());
  double sum_sq = 0;
  long long num_targets = 0, iterations = 0;
  for (int f = 0; f < num_frames; ++f) {
    MotionFrameFromConfiguration(model, out.q[f], f, &out.motion);
    const FrameIkFigures& fr = out.frames[f];
    if (!fr.solved) continue;
    ++summary.num_solved;
    summary.num_reinitialised += fr.reinitialised;
    summary.num_root_fallbacks += root_fallback[f];
    sum_sq += fr.rms_m * fr.rms_m * fr.num_targets;
    num_targets += fr.num_targets;
    iterations += fr.iterations;
    summary.num_far_left_out += fr.num_dropped;
    summary.max_m = std::max(summary.max_m, fr.max_m);
  }
  summary.rms_m = num_targets ? std::sqrt(sum_sq / num_targets) : 0;
  summary.mean_iterations = summary.num_solved ? double(iterations) / summary.num_solved : 0;
  if (!summary.markers_missing.empty()) {
    std::string names;
    for (const std::string& n : summary.markers_missing) names += (names.empty() ? "" : ", ") + n;
    summary.warnings.push_back("model markers the take lacks: " + names);
  }
  if (summary.num_solved < num_frames)
    summary.warnings.push_back(std::to_string(num_frames - summary.num_solved) +
                               " frames with fewer than three markers keep the pose before them");
  if (summary.num_root_fallbacks > 0)
    summary.warnings.push_back(std::to_string(summary.num_root_fallbacks) +
                               " frames started with fewer than three root markers: placed from all markers");
  summary.termination = summary.num_solved > 0 ? Termination::kConverged : Termination::kFailed;
  if (summary.num_solved == 0) summary.message = "no frame has three markers of the model";
  summary.elapsed_s = stopwatch.ElapsedS();
  return out;
}

}  // namespace mocap
