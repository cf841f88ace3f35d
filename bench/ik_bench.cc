// `mocap bench ik`: inverse kinematics of a simulated walk (the full-body model, 40 markers, 1 mm noise) in
// frames per second: the fast path (ik/pose_solver.h: Levenberg-Marquardt with analytic joint twists, warm
// started, in fixed chunks) on one and two threads, against a plain reference on one thread: Ceres per
// frame (the problem built once, targets updated, warm started), one autodiff residual per marker over its
// chain's joint blocks, Cauchy loss, dense QR. Both must find the same poses; the note gives the largest
// angle between them. Then OpenSim's gait2354 (coordinate joints) on one and two threads.
#include <cmath>
#include <random>
#include <vector>

#include <ceres/ceres.h>

#include "bench/bench.h"
#include "core/configuration.h"
#include "core/data_dir.h"
#include "core/forward_kinematics.h"
#include "core/io/model_json.h"
#include "ik/inverse_kinematics.h"
#include "sim/procedural_motions.h"

namespace mocap::bench {

namespace {

// x_i(q) - target for one marker, over the q blocks of its chain (root first, joints with coordinates).
struct ChainResidual {
  const KinematicModel* model;
  std::vector<int> chain;
  int marker;
  const Eigen::Vector3d* target;

  template <typename T>
  bool operator()(T const* const* p, T* residual) const {
    Rigid3<T> world_from_segment;
    int block = 0;
    for (std::size_t c = 0; c < chain.size(); ++c) {
      const Joint& joint = model->joint(chain[c]);
      const T* q = ConfigurationSize(joint.type) > 0 ? p[block++] : nullptr;
      const Rigid3<T> parent_from_joint = ParentFromJoint<T>(joint, joint.offset_in_parent.cast<T>(), q);
      world_from_segment = c == 0 ? parent_from_joint : world_from_segment * parent_from_joint;
    }
    const Eigen::Matrix<T, 3, 1> x = world_from_segment * model->marker(marker).offset_in_segment.cast<T>();
    for (int k = 0; k < 3; ++k) residual[k] = x[k] - T((*target)[k]);
    return true;
  }
};

// The reference: one Ceres problem over one frame's q, solved per frame from the frame before.
std::vector<Eigen::VectorXd> CeresIk(const KinematicModel& model, const MarkerTrajectories& markers,
                                     const Eigen::VectorXd& start) {
  Eigen::VectorXd q = start;
  std::vector<Eigen::Vector3d> targets(model.NumMarkers(), Eigen::Vector3d::Zero());
  ceres::Problem problem;
  for (int i = 0; i < model.NumMarkers(); ++i) {
    std::vector<int> chain;
    for (int j = model.marker(i).segment; j >= 0; j = model.joint(j).parent) chain.insert(chain.begin(), j);
    auto* cost = new ceres::DynamicAutoDiffCostFunction<ChainResidual, 4>(
        new ChainResidual{&model, chain, i, &targets[i]});
    std::vector<double*> blocks;
    for (const int j : chain) {
      const int nq = ConfigurationSize(model.joint(j).type);
      if (nq == 0) continue;
      cost->AddParameterBlock(nq);
      blocks.push_back(q.data() + model.ConfigurationOffset(j));
    }
    cost->SetNumResiduals(3);
    problem.AddResidualBlock(cost, new ceres::CauchyLoss(0.02), blocks);
  }
  for (int j = 0; j < model.NumJoints(); ++j) {
    double* block = q.data() + model.ConfigurationOffset(j);
    const Joint& joint = model.joint(j);
    if (!problem.HasParameterBlock(block)) continue;
    if (joint.type == JointType::kFree)
      problem.SetManifold(
          block, new ceres::ProductManifold<ceres::EuclideanManifold<3>, ceres::EigenQuaternionManifold>());
    if (joint.type == JointType::kBall) problem.SetManifold(block, new ceres::EigenQuaternionManifold());
    for (std::size_t a = 0;
         joint.type != JointType::kFree && joint.type != JointType::kBall && a < joint.limits_rad.size();
         ++a) {
      problem.SetParameterLowerBound(block, static_cast<int>(a), joint.limits_rad[a].first);
      problem.SetParameterUpperBound(block, static_cast<int>(a), joint.limits_rad[a].second);
    }
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.function_tolerance = 1e-6;
  std::vector<Eigen::VectorXd> out;
  for (int f = 0; f < markers.NumFrames(); ++f) {
    for (int i = 0; i < model.NumMarkers(); ++i) targets[i] = markers.At(f, i)->position_in_world;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    out.push_back(q);
  }
  return out;
}

}  // namespace

std::vector<BenchFigure> RunIkBench(const BenchOptions& options) {
  const KinematicModel model = ReadModelJson((DataDir() / "models" / "fullbody.json").string());
  sim::WalkOptions walk_options;
  walk_options.num_steps = options.quick ? 1 : 10;
  const Motion walk = sim::Walk(model, walk_options, 120);
  MarkerTrajectories markers(model.MarkerNames(), walk.NumFrames(), 120);
  std::mt19937 rng(1);
  std::normal_distribution<double> noise(0, 1e-3);
  for (int f = 0; f < walk.NumFrames(); ++f) {
    const std::vector<Eigen::Vector3d> x = MarkerPositionsInWorld(model, SegmentPosesInWorld(model, walk, f));
    for (int i = 0; i < model.NumMarkers(); ++i) {
      MarkerSample s;
      s.position_in_world = x[i] + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      markers.Set(f, i, s);
    }
  }
  const double frames = walk.NumFrames();
  InverseKinematicsOptions one, two;
  one.num_threads = 1;
  two.num_threads = 2;
  one.rest_prior_sd_rad = two.rest_prior_sd_rad = 0;  // The reference has no prior: the same problem.
  one.max_marker_jump_m = two.max_marker_jump_m = 0;
  one.solver.outlier_distance_m = two.solver.outlier_distance_m = 0;
  InverseKinematics fast;
  const double fast_s =
      BestTimeS([&] { fast = SolveInverseKinematics(model, markers, one); }, options.quick ? 1 : 3, 0);
  const double two_s =
      BestTimeS([&] { SolveInverseKinematics(model, markers, two); }, options.quick ? 1 : 3, 0);
  std::vector<Eigen::VectorXd> reference;
  const double reference_s = BestTimeS([&] { reference = CeresIk(model, markers, fast.q[0]); }, 1, 0);
  double worst_deg = 0;
  for (int f = 0; f < walk.NumFrames(); ++f) {
    Motion a(model.JointNames(), 1, 120), b(model.JointNames(), 1, 120);
    MotionFrameFromConfiguration(model, fast.q[f], 0, &a);
    MotionFrameFromConfiguration(model, reference[f], 0, &b);
    for (int j = 0; j < model.NumJoints(); ++j)
      worst_deg =
          std::max(worst_deg, a.LocalRotation(0, j).angularDistance(b.LocalRotation(0, j)) * 180 / M_PI);
  }
  std::vector<BenchFigure> figures;
  BenchFigure f{
      "full-body walk, analytic LM (1 thread)",
      fast_s,
      frames,
      "frames",
      "Ceres autodiff per frame (1 thread)",
      reference_s,
      Format("40 markers, nv 52; %.2f iterations per frame; largest angle between the two solutions %.3f deg",
             fast.summary.mean_iterations, worst_deg)};
  f.values["mean_iterations"] = fast.summary.mean_iterations;
  f.values["largest_angle_between_deg"] = worst_deg;
  figures.push_back(f);
  BenchFigure t{"full-body walk, analytic LM (2 threads)",
                two_s,
                frames,
                "frames",
                "the same on 1 thread",
                fast_s,
                "fixed chunks of 256 frames, each started from its own initial pose"};
  figures.push_back(t);

  // gait2354 (data/models/gait2354.json, OpenSim's generic model: coordinate joints with spline knees, 23
  // coordinates, 39 markers): every coordinate swinging smoothly over a third of its range (within +-1 rad),
  // markers from forward kinematics with 1 mm noise; OpenSim's problem (no robust loss, no prior).
  const KinematicModel gait = ReadModelJson((DataDir() / "models" / "gait2354.json").string());
  const int gait_frames = options.quick ? 60 : 1200;
  MarkerTrajectories gait_markers(gait.MarkerNames(), gait_frames, 120);
  for (int frame = 0; frame < gait_frames; ++frame) {
    Eigen::VectorXd q = Neutral(gait);
    for (const std::string& name : gait.CoordinateNames()) {
      const auto ref = gait.FindCoordinate(name);
      const Coordinate& c = gait.joint(ref->joint).coordinates[ref->index];
      const double lo = std::max(c.range.first, -1.0), hi = std::min(c.range.second, 1.0);
      if (c.locked || !(hi > lo)) continue;
      q[ref->q_index] =
          c.default_value + (hi - lo) / 6 * std::sin(2 * M_PI * (0.7 + 0.05 * ref->q_index) * frame / 120.0);
    }
    const std::vector<Eigen::Vector3d> x = MarkerPositionsInWorld(gait, SegmentPosesInWorld(gait, q));
    for (int i = 0; i < gait.NumMarkers(); ++i) {
      MarkerSample sample;
      sample.position_in_world = x[i] + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      gait_markers.Set(frame, i, sample);
    }
  }
  InverseKinematicsOptions gait_one = one, gait_two = two;
  gait_one.solver.robust_scale_m = gait_two.solver.robust_scale_m = 0;
  InverseKinematics gait_ik;
  const double gait_s = BestTimeS([&] { gait_ik = SolveInverseKinematics(gait, gait_markers, gait_one); },
                                  options.quick ? 1 : 3, 0);
  const double gait_two_s =
      BestTimeS([&] { SolveInverseKinematics(gait, gait_markers, gait_two); }, options.quick ? 1 : 3, 0);
  BenchFigure g{"gait2354, analytic LM (1 thread)",
                gait_s,
                double(gait_frames),
                "frames",
                "",
                0,
                Format("23 coordinates, 39 markers; %.2f iterations per frame; marker RMS %.2f mm",
                       gait_ik.summary.mean_iterations, gait_ik.summary.rms_m * 1e3)};
  figures.push_back(g);
  figures.push_back({"gait2354, analytic LM (2 threads)", gait_two_s, double(gait_frames), "frames",
                     "the same on 1 thread", gait_s, "fixed chunks of 256 frames"});
  return figures;
}

}  // namespace mocap::bench
