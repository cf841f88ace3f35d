// `mocap bench calib`: the wand calibration of the default scenario (walk-two-speeds: 12 cameras, sigma =
// 0.2 px, the lab's ghosts and reflections) from nominal intrinsics, on its 600-frame wave and on a
// 2000-frame wave (--quick: 4 cameras, 120 frames), with the Schur solver against the plain reference (the
// same problem by sparse normal Cholesky, no elimination ordering). Figures: the total of each solver and
// their ratio, each stage (detection, initialisation, every adjustment round), one Ceres iteration as
// residual-block evaluations per second, and the reduced camera system with its dense Cholesky flops against
// this machine's measured GEMM rate: where the time goes and how far from a limit it is. Both solvers must
// reach the same rig; the note says how close they are.
#include <algorithm>
#include <cmath>
#include <ctime>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "bench/bench.h"
#include "calib/wand_calibration.h"
#include "sim/scenario.h"
#include "sim/session.h"

namespace mocap::bench {

namespace {

struct Wave {
  Take take;
  CameraRig nominal;  // The true image sizes, nominal intrinsics (60 degrees, no distortion).
  int num_cameras = 0;
};

Wave SimulateWave(int num_cameras, int num_frames) {
  sim::Scenario scenario = sim::BuiltinScenario("walk-two-speeds");
  scenario.takes.clear();
  scenario.lframe_enabled = false;
  scenario.rig.num_cameras = num_cameras;
  scenario.wand.num_frames = num_frames;
  sim::SimulationOptions quiet;
  quiet.show_progress = false;
  const sim::SimulatedSession session = sim::SimulateSession(scenario, quiet);
  Wave wave{session.wand->observed.take, {}, session.rig.NumCameras()};
  for (const Camera& c : session.rig.cameras)
    wave.nominal.cameras.push_back(NominalCamera(c.name, c.width_px, c.height_px, 60));
  return wave;
}

struct Run {
  WandCalibration calibration;
  double seconds = 0;      // Best wall time of CalibrateWithWand.
  double cpu_seconds = 0;  // Process CPU time of that run: on a shared machine, the wall time's floor.
};

Run Calibrate(const Wave& wave, BundleAdjustmentSolver solver, int runs) {
  WandCalibrationOptions options;
  options.solver = solver;
  Run run;
  double best = 1e300;
  run.seconds = BestTimeS(
      [&] {
        const std::clock_t start = std::clock();
        WandCalibration c = CalibrateWithWand(wave.take, wave.nominal, options);
        if (c.summary.elapsed_s < best) {
          best = c.summary.elapsed_s;
          run.cpu_seconds = static_cast<double>(std::clock() - start) / CLOCKS_PER_SEC;
          run.calibration = std::move(c);
        }
      },
      runs, 0);
  return run;
}

// The largest differences between two rigs of the same cameras in the same frame.
struct RigDifference {
  bool same_cameras = false;  // Both rigs hold the same number of cameras, one or more.
  double centre_m = 0, rotation_deg = 0, focal_rel = 0;
  // Two solutions of the same least-squares problem at the solvers' tolerances (1e-10 relative) differ far
  // less than the noise leaves (~1 mm, 0.05 degrees, 1e-4 in focal length): bounds 100-1000 times smaller.
  bool SameRig() const { return same_cameras && centre_m < 1e-6 && rotation_deg < 1e-4 && focal_rel < 1e-6; }
};

RigDifference Compare(const CameraRig& a, const CameraRig& b) {
  RigDifference d;
  d.same_cameras = a.NumCameras() == b.NumCameras() && a.NumCameras() > 0;
  for (int k = 0; k < a.NumCameras() && k < b.NumCameras(); ++k) {
    const Camera &x = a.cameras[k], &y = b.cameras[k];
    d.centre_m = std::max(d.centre_m, (x.CentreInWorld() - y.CentreInWorld()).norm());
    d.rotation_deg = std::max(
        d.rotation_deg,
        Eigen::AngleAxisd(x.cam_from_world.rotation.conjugate() * y.cam_from_world.rotation).angle() * 180 /
            M_PI);
    d.focal_rel =
        std::max({d.focal_rel, std::abs(x.fx_px() / y.fx_px() - 1), std::abs(x.fy_px() / y.fy_px() - 1)});
  }
  return d;
}

// All adjustment rounds (problem set-up and outlier rejection included) over all their Ceres iterations.
double SecondsPerIteration(const WandCalibrationSummary& s) {
  const double rounds_s = std::accumulate(s.round_seconds.begin(), s.round_seconds.end(), 0.0);
  return s.num_iterations > 0 ? rounds_s / s.num_iterations : 0;
}

// The figures of one wave: both totals, then the stages and one iteration of each solver. The Schur solver
// runs `runs` times (best time); the reference, slower, once.
void AddWaveFigures(const std::string& label, const Wave& wave, int runs, double gemm_flops_per_s,
                    std::vector<BenchFigure>* figures) {
  const Run schur = Calibrate(wave, BundleAdjustmentSolver::kSchur, runs);
  const Run plain = Calibrate(wave, BundleAdjustmentSolver::kPlainSparse, 1);
  const WandCalibrationSummary &s = schur.calibration.summary, &p = plain.calibration.summary;
  const RigDifference d = Compare(schur.calibration.rig, plain.calibration.rig);
  figures->push_back(
      {label + ": calibration, Schur",
       schur.seconds,
       static_cast<double>(s.num_wand_frames),
       "frame",
       "plain sparse normal Cholesky",
       plain.seconds,
       std::string("terminations ") + TerminationName(s.termination) + " / " +
           TerminationName(p.termination) + "; same rig: " + (d.SameRig() ? "yes" : "NO") +
           Format(" (centres within %.1e m, orientations within %.1e deg, ", d.centre_m, d.rotation_deg) +
           Format("focal lengths within %.1e relative); RMS %.4f / %.4f px", d.focal_rel,
                  s.rms_reprojection_px, p.rms_reprojection_px),
       {{"cpu_seconds", schur.cpu_seconds},
        {"reference_cpu_seconds", plain.cpu_seconds},
        {"max_centre_difference_m", d.centre_m},
        {"max_rotation_difference_deg", d.rotation_deg},
        {"max_focal_difference_rel", d.focal_rel}}});
  const double camera_frames = static_cast<double>(wave.take.num_frames) * wave.num_cameras;
  const double pairs = wave.num_cameras * (wave.num_cameras - 1) / 2.0;
  // Free parameters per camera with the default options: fx fy cx cy k1 k2 p1 p2 (k3 fixed), and the pose
  // (6) except the first camera's (the gauge). Each wand frame is a 5-dimensional block (a point and a unit
  // direction), eliminated first by the Schur solver.
  constexpr int kIntrinsicsPerCamera = 8, kPosePerCamera = 6, kWandBlock = 5;
  const double rcs = kIntrinsicsPerCamera * wave.num_cameras + kPosePerCamera * (wave.num_cameras - 1);
  const double cholesky_flops = std::pow(rcs, 3) / 3;
  for (const auto& [name, run] : {std::pair<std::string, const Run*>{"Schur", &schur}, {"plain", &plain}}) {
    const WandCalibrationSummary& r = run->calibration.summary;
    figures->push_back(
        {"  " + name + ": detection", r.detection_seconds, camera_frames, "camera frame", "", 0, ""});
    figures->push_back({"  " + name + ": initialisation", r.initialisation_seconds, pairs, "camera pair", "",
                        0, "relative poses by essential matrix, spanning tree, triangulated wand poses"});
    for (std::size_t k = 0; k < r.round_seconds.size(); ++k) {
      figures->push_back({"  " + name + Format(": adjustment round %.0f", k + 1), r.round_seconds[k], 1,
                          "round", "", 0, ""});
    }
    const double per_iteration_s = SecondsPerIteration(r);
    std::map<std::string, double> values = {{"iterations", static_cast<double>(r.num_iterations)},
                                            {"residual_blocks", static_cast<double>(r.num_observations)},
                                            {"parameters", static_cast<double>(r.num_parameters)}};
    std::string note =
        Format("%.0f iterations over %.0f rounds (adjustment time / iterations, problem set-up included); ",
               r.num_iterations, r.num_rounds) +
        "rate = residual blocks evaluated with their Jacobians per second; ";
    if (run == &schur) {
      const double cameras_per_frame =
          r.num_wand_frames > 0 ? r.num_observations / (3.0 * r.num_wand_frames) : 0;
      // Eliminating one wand frame seen by c cameras updates the reduced system by a rank-5 product of the
      // frame's 14 c camera columns: about 5 (14 c)^2 multiply-adds, 2 flops each.
      constexpr double kPerCamera = kIntrinsicsPerCamera + kPosePerCamera;
      const double schur_flops =
          2.0 * kWandBlock * std::pow(kPerCamera * cameras_per_frame, 2) * r.num_wand_frames;
      const double linear_algebra_s = (cholesky_flops + schur_flops) / gemm_flops_per_s;
      note += Format("reduced camera system %.0f x %.0f (%.0f cameras x 14 parameters, ", rcs, rcs,
                     wave.num_cameras) +
              Format(
                  "the first camera's pose fixed): dense Cholesky %.2g flop; eliminating the wand frames "
                  "(%.1f cameras each) ~%.2g flop; ",
                  cholesky_flops, cameras_per_frame, schur_flops) +
              Format(
                  "both at the GEMM rate %.2g s = %.1f%% of the iteration: the rest is the Jacobians "
                  "(automatic differentiation) and Ceres' bookkeeping",
                  linear_algebra_s, 100 * linear_algebra_s / per_iteration_s);
      values["reduced_camera_system_size"] = rcs;
      values["cholesky_flops"] = cholesky_flops;
      values["schur_update_flops"] = schur_flops;
    } else {
      note +=
          Format("normal equations of all %.0f parameters, sparse Cholesky (SuiteSparse)", r.num_parameters);
    }
    const bool fast = run == &schur;
    figures->push_back({"  " + name + ": one Ceres iteration", per_iteration_s,
                        static_cast<double>(r.num_observations), "residual block",
                        fast ? "plain: one Ceres iteration" : "", fast ? SecondsPerIteration(p) : 0, note,
                        values});
  }
}

}  // namespace

std::vector<BenchFigure> RunCalibBench(const BenchOptions& options) {
  std::vector<BenchFigure> figures;
  const bool quick = options.quick;
  // The limit a dense factorisation meets: Eigen GEMM, double, one thread.
  double gemm_flops_per_s = 0;
  {
    const int n = quick ? 100 : 500;
    const Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n), b = Eigen::MatrixXd::Random(n, n);
    Eigen::MatrixXd c(n, n);
    const double s = BestTimeS([&] { c.noalias() = a * b; }, quick ? 1 : 3, quick ? 0 : 0.2);
    gemm_flops_per_s = 2.0 * n * n * n / s;
    figures.push_back({Format("peak: Eigen GEMM %.0f^3 (1 thread)", n), s, 2.0 * n * n * n, "flop", "", 0,
                       "the practical double-precision flop limit of one core"});
  }
  if (quick) {
    AddWaveFigures("4 cameras, 120 frames", SimulateWave(4, 120), 1, gemm_flops_per_s, &figures);
    return figures;
  }
  AddWaveFigures("12 cameras, 600 frames", SimulateWave(12, 600), 2, gemm_flops_per_s, &figures);
  AddWaveFigures("12 cameras, 2000 frames", SimulateWave(12, 2000), 1, gemm_flops_per_s, &figures);
  return figures;
}

}  // namespace mocap::bench
