#include "calib/target_calibration.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <ceres/ceres.h>
#include <ceres/product_manifold.h>
#include <opencv2/calib3d.hpp>

#include "calib/opencv_pose.h"
#include "calib/reprojection_tally.h"
#include "core/camera_mapping.h"
#include "core/error.h"
#include "core/stopwatch.h"

namespace mocap {

namespace {

struct PointObservation {
  Eigen::Vector3d point_in_target;
  Eigen::Vector2d pixel_px;
  bool inlier = true;
};

// One camera's usable view of one frame.
struct View {
  int camera = 0;  // Internal index.
  int frame = 0;   // Observation frame number.
  std::vector<PointObservation> points;
  Rigid3d cam_from_target;
};

// How far a view's target points spread off the line that best fits them: the second principal standard
// deviation of their positions over the first (0 for points on one line).
double SpreadOffTheirLine(const std::vector<PointObservation>& points) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const PointObservation& p : points) mean += p.point_in_target;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const PointObservation& p : points)
    scatter += (p.point_in_target - mean) * (p.point_in_target - mean).transpose();
  const Eigen::Vector3d variances = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues();
  return variances(2) > 0 ? std::sqrt(std::max(0.0, variances(1)) / variances(2)) : 0;
}

// world_from_target as one Ceres block, so that a frame's pose is one independent set for Schur elimination:
// the rotation (x, y, z, w, Eigen's order), then the translation.
struct TargetPose {
  std::array<double, 7> pose{0, 0, 0, 1, 0, 0, 0};
  Eigen::Map<Eigen::Quaterniond> rotation() { return Eigen::Map<Eigen::Quaterniond>(pose.data()); }
  Eigen::Map<Eigen::Vector3d> translation() { return Eigen::Map<Eigen::Vector3d>(pose.data() + 4); }
  Rigid3d WorldFromTarget() const {
    return Rigid3d(Eigen::Quaterniond(pose[3], pose[0], pose[1], pose[2]),
                   Eigen::Vector3d(pose[4], pose[5], pose[6]));
  }
};

struct TargetReprojection {
  CameraModel model;
  Eigen::Vector2d observed_px;
  Eigen::Vector3d point_in_target;
  double aspect_ratio;  // fy / fx when the ratio is held; 0 otherwise.
  template <typename T>
  bool operator()(const T* intrinsics, const T* cam_rotation, const T* cam_translation, const T* target_pose,
                  T* residual) const {
    const Eigen::Map<const Eigen::Quaternion<T>> q_cam(cam_rotation), q_target(target_pose);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t_cam(cam_translation), t_target(target_pose + 4);
    const Eigen::Matrix<T, 3, 1> point_in_world = q_target * point_in_target.cast<T>() + t_target;
    const Eigen::Matrix<T, 3, 1> point_in_cam = q_cam * point_in_world + t_cam;
    if (!(point_in_cam.z() > T(1e-9))) return false;
    std::array<T, kMaxNumIntrinsics> k;
    std::copy(intrinsics, intrinsics + kMaxNumIntrinsics, k.begin());
    if (aspect_ratio > 0) k[1] = k[0] * T(aspect_ratio);
    const Eigen::Matrix<T, 2, 1> pixel = PixelFromCam(model, k.data(), point_in_cam);
    residual[0] = pixel[0] - T(observed_px.x());
    residual[1] = pixel[1] - T(observed_px.y());
    return true;
  }
};

std::optional<Eigen::Vector2d> Residual(const Camera& camera, const TargetPose& pose,
                                        const PointObservation& p) {
  const Eigen::Vector3d point_in_cam = camera.cam_from_world * (pose.WorldFromTarget() * p.point_in_target);
  if (!(point_in_cam.z() > 1e-9)) return std::nullopt;
  return PixelFromCam(camera.model, camera.intrinsics.data(), point_in_cam) - p.pixel_px;
}

cv::Mat CameraMatrix(const Camera& c) {
  return (cv::Mat_<double>(3, 3) << c.fx_px(), 0, c.cx_px(), 0, c.fy_px(), c.cy_px(), 0, 0, 1);
}
cv::Mat DistortionVector(const Camera& c) {
  return (cv::Mat_<double>(1, 5) << c.intrinsics[4], c.intrinsics[5], c.intrinsics[6], c.intrinsics[7],
          c.intrinsics[8]);
}

void ToCv(const View& v, std::vector<cv::Point3f>& object, std::vector<cv::Point2f>& image) {
  for (const PointObservation& p : v.points) {
    object.emplace_back(p.point_in_target.x(), p.point_in_target.y(), p.point_in_target.z());
    image.emplace_back(p.pixel_px.x(), p.pixel_px.y());
  }
}

// Median reprojection error (px) in camera b of the views of b, predicted from a's views through b_from_a.
double MedianPredictionErrorPx(const Rigid3d& b_from_a, const Camera& b,
                               const std::vector<std::pair<const View*, const View*>>& shared) {
  std::vector<double> errors;
  for (const auto& [va, vb] : shared) {
    const Rigid3d b_from_target = b_from_a * va->cam_from_target;
    for (const PointObservation& p : vb->points) {
      const Eigen::Vector3d x = b_from_target * p.point_in_target;
      errors.push_back(x.z() > 1e-9 ? (PixelFromCam(b.model, b.intrinsics.data(), x) - p.pixel_px).norm()
                                    : std::numeric_limits<double>::infinity());
    }
  }
  std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
  return errors[errors.size() / 2];
}

}  // namespace

void TargetCalibrationOptions::Check() const {
  MOCAP_CHECK(min_points_per_view >= 4, "min_points_per_view must be >= 4");
  MOCAP_CHECK(min_view_spread >= 0 && min_view_spread <= 1, "min_view_spread must be in [0, 1]");
  MOCAP_CHECK(min_views_for_intrinsics >= 1, "min_views_for_intrinsics must be >= 1");
  MOCAP_CHECK(huber_px >= 0, "huber_px must be >= 0");
  MOCAP_CHECK(outlier_threshold_sigmas == 0 || outlier_threshold_sigmas >= 2,
              "outlier_threshold_sigmas must be 0 or >= 2");
  MOCAP_CHECK(max_iterations >= 1, "max_iterations must be >= 1");
  MOCAP_CHECK(max_plausible_rms_px > 0, "max_plausible_rms_px must be > 0");
  MOCAP_CHECK(num_threads >= 1, "num_threads must be >= 1");
}

std::string TargetCalibrationSummary::BriefReport() const {
  std::ostringstream out;
  out.precision(4);
  out << StageSummary::BriefReport("target calibration") << "\n  " << num_views << " views in " << num_frames
      << " frames (" << num_shared_frames << " seen by two or more cameras); RMS reprojection "
      << rms_reprojection_px << " px\n";
  for (const TargetCameraFigures& c : cameras) {
    out << "  " << c.name << ": " << c.num_views << " views, " << c.num_points << " points, RMS "
        << c.rms_reprojection_px << " px, " << c.num_outliers << " outliers, coverage " << c.coverage << "\n";
  }
  for (const std::string& w : warnings) out << "  warning: " << w << "\n";
  return out.str();
}

TargetCalibration CalibrateWithTarget(const TargetObservations& observations, const CalibrationTarget& target,
                                      const CameraRig& initial_rig, const TargetCalibrationOptions& options) {
  options.Check();
  target.Check();
  observations.Check();
  const Stopwatch stopwatch;
  TargetCalibration result;
  TargetCalibrationSummary& summary = result.summary;
  auto fail = [&](const std::string& message) {
    summary.termination = Termination::kFailed;
    summary.message = message;
    summary.elapsed_s = stopwatch.ElapsedS();
    return result;
  };

  // Cameras: the observed ones, in the rig's order.
  const CameraMapping mapping =
      MapTakeOntoRig(observations.cameras, initial_rig, "target observations", MissingRigCameras::kAllow);
  std::vector<int> internal_of_observed(observations.cameras.size(), -1);
  std::vector<Camera> cameras;
  for (int k = 0; k < initial_rig.NumCameras(); ++k) {
    const int c = mapping.take_from_rig[k];
    if (c < 0) {
      summary.warnings.push_back("camera " + initial_rig.cameras[k].name +
                                 " has no target observations: left out");
      continue;
    }
    internal_of_observed[c] = static_cast<int>(cameras.size());
    cameras.push_back(initial_rig.cameras[k]);
    cameras.back().cam_from_world = Rigid3d();
  }
  const int num_cameras = static_cast<int>(cameras.size());
  summary.cameras.resize(num_cameras);
  for (int k = 0; k < num_cameras; ++k) summary.cameras[k].name = cameras[k].name;

  // 1. Views.
  std::map<std::pair<int, int>, View> by_camera_frame;
  for (const TargetObservation& o : observations.observations) {
    const auto p = target.points_in_target.find(o.point_id);
    if (p == target.points_in_target.end()) {
      throw Error("target observations",
                  "frame " + std::to_string(o.frame) + ", camera " + observations.cameras[o.camera],
                  "point_id " + std::to_string(o.point_id) + " is not a point of the target");
    }
    const int k = internal_of_observed[o.camera];
    View& v = by_camera_frame[{k, o.frame}];
    v.camera = k;
    v.frame = o.frame;
    v.points.push_back({p->second, o.pixel_px, true});
  }
  std::vector<View> views;
  for (auto& [key, v] : by_camera_frame) {
    if (static_cast<int>(v.points.size()) >= options.min_points_per_view &&
        SpreadOffTheirLine(v.points) >= options.min_view_spread) {
      views.push_back(std::move(v));
    } else {
      summary.cameras[v.camera].num_outliers += static_cast<int>(v.points.size());
    }
  }
  std::vector<std::vector<int>> views_of_camera(num_cameras);
  for (std::size_t i = 0; i < views.size(); ++i)
    views_of_camera[views[i].camera].push_back(static_cast<int>(i));
  {
    std::string blind;
    for (int k = 0; k < num_cameras; ++k)
      if (views_of_camera[k].empty()) blind += (blind.empty() ? "" : ", ") + cameras[k].name;
    if (!blind.empty()) {
      return fail("no view of the target with at least " + std::to_string(options.min_points_per_view) +
                  " points in camera " + blind);
    }
  }

  // 2-3. Intrinsics and poses per view.
  const int calibrate_flags = (options.fix_aspect_ratio ? cv::CALIB_FIX_ASPECT_RATIO : 0) |
                              (options.fix_principal_point ? cv::CALIB_FIX_PRINCIPAL_POINT : 0) |
                              (options.fix_tangential ? cv::CALIB_ZERO_TANGENT_DIST : 0) |
                              (options.fix_k3 ? cv::CALIB_FIX_K3 : 0) |
                              (target.IsPlanar() ? 0 : cv::CALIB_USE_INTRINSIC_GUESS);
  for (int k = 0; k < num_cameras; ++k) {
    Camera& camera = cameras[k];
    const std::vector<int>& mine = views_of_camera[k];
    summary.cameras[k].num_views = static_cast<int>(mine.size());
    if (!options.intrinsics_given && !options.fix_intrinsics &&
        static_cast<int>(mine.size()) >= options.min_views_for_intrinsics) {
      std::vector<std::vector<cv::Point3f>> object(mine.size());
      std::vector<std::vector<cv::Point2f>> image(mine.size());
      for (std::size_t i = 0; i < mine.size(); ++i) ToCv(views[mine[i]], object[i], image[i]);
      cv::Mat k_matrix = CameraMatrix(camera), distortion = DistortionVector(camera);
      std::vector<cv::Mat> rvecs, tvecs;
      try {
        summary.cameras[k].initial_rms_px =
            cv::calibrateCamera(object, image, cv::Size(camera.width_px, camera.height_px), k_matrix,
                                distortion, rvecs, tvecs, calibrate_flags);
        summary.cameras[k].intrinsics_from_views = true;
        camera.fx_px() = k_matrix.at<double>(0, 0);
        camera.fy_px() = k_matrix.at<double>(1, 1);
        camera.cx_px() = k_matrix.at<double>(0, 2);
        camera.cy_px() = k_matrix.at<double>(1, 2);
        for (int i = 0; i < 5; ++i) camera.intrinsics[4 + i] = distortion.at<double>(i);
      } catch (const cv::Exception& e) {
        summary.warnings.push_back(camera.name + ": calibrateCamera failed (" + e.err +
                                   "); initial intrinsics kept");
      }
    } else if (!options.intrinsics_given && !options.fix_intrinsics) {
      summary.warnings.push_back(camera.name + ": " + std::to_string(mine.size()) +
                                 " views, too few for calibrateCamera; its initial intrinsics are the start");
    }
    const cv::Mat k_matrix = CameraMatrix(camera), distortion = DistortionVector(camera);
    for (int i : mine) {
      std::vector<cv::Point3f> object;
      std::vector<cv::Point2f> image;
      ToCv(views[i], object, image);
      cv::Mat rvec, tvec;
      cv::solvePnP(object, image, k_matrix, distortion, rvec, tvec, false, cv::SOLVEPNP_ITERATIVE);
      views[i].cam_from_target = RigidFromRvecTvec(rvec, tvec);
    }
  }

  // 4. Camera graph over shared frames, maximum spanning tree from the first camera.
  std::map<int, std::vector<int>> views_of_frame;
  for (std::size_t i = 0; i < views.size(); ++i)
    views_of_frame[views[i].frame].push_back(static_cast<int>(i));
  summary.num_views = static_cast<int>(views.size());
  summary.num_frames = static_cast<int>(views_of_frame.size());
  std::vector<std::vector<std::vector<std::pair<const View*, const View*>>>> shared(
      num_cameras, std::vector<std::vector<std::pair<const View*, const View*>>>(num_cameras));
  for (const auto& [frame, list] : views_of_frame) {
    if (list.size() >= 2) ++summary.num_shared_frames;
    for (int i : list)
      for (int j : list)
        if (views[i].camera != views[j].camera)
          shared[views[i].camera][views[j].camera].push_back({&views[i], &views[j]});
  }
  std::vector<bool> placed(num_cameras, false);
  placed[0] = true;
  for (int added = 1; added < num_cameras; ++added) {
    int from = -1, to = -1;
    std::size_t best = 0;
    for (int a = 0; a < num_cameras; ++a) {
      if (!placed[a]) continue;
      for (int b = 0; b < num_cameras; ++b)
        if (!placed[b] && shared[a][b].size() > best) from = a, to = b, best = shared[a][b].size();
    }
    if (to < 0) {
      std::string missing;
      for (int k = 0; k < num_cameras; ++k)
        if (!placed[k]) missing += (missing.empty() ? "" : ", ") + cameras[k].name;
      return fail("the camera graph is not connected: " + missing + " saw the target in no frame with " +
                  cameras[0].name + "'s group");
    }
    std::optional<Rigid3d> best_pose;
    double best_error = std::numeric_limits<double>::infinity();
    for (const auto& [va, vb] : shared[from][to]) {
      const Rigid3d b_from_a = vb->cam_from_target * va->cam_from_target.Inverse();
      const double error = MedianPredictionErrorPx(b_from_a, cameras[to], shared[from][to]);
      if (!best_pose || error < best_error) best_pose = b_from_a, best_error = error;
    }
    cameras[to].cam_from_world = *best_pose * cameras[from].cam_from_world;
    placed[to] = true;
  }

  // Initial target poses: from the view with the most points.
  std::map<int, TargetPose> poses;
  for (const auto& [frame, list] : views_of_frame) {
    const int best = *std::max_element(list.begin(), list.end(), [&](int a, int b) {
      return views[a].points.size() < views[b].points.size();
    });
    const Rigid3d world_from_target =
        cameras[views[best].camera].cam_from_world.Inverse() * views[best].cam_from_target;
    TargetPose& pose = poses[frame];
    pose.rotation() = world_from_target.rotation.normalized();
    pose.translation() = world_from_target.translation;
  }
  summary.initialisation_seconds = stopwatch.ElapsedS();

  // 5. Bundle adjustment.
  const Stopwatch adjustment_stopwatch;
  std::vector<double> aspect(num_cameras, 0);
  std::vector<int> fixed;
  if (options.fix_aspect_ratio) fixed.push_back(1);
  if (options.fix_principal_point) fixed.insert(fixed.end(), {2, 3});
  if (options.fix_tangential) fixed.insert(fixed.end(), {6, 7});
  if (options.fix_k3) fixed.push_back(8);
  for (int i = NumIntrinsics(CameraModel::kOpenCv); i < kMaxNumIntrinsics; ++i) fixed.push_back(i);
  for (int k = 0; k < num_cameras; ++k)
    if (options.fix_aspect_ratio) aspect[k] = cameras[k].fy_px() / cameras[k].fx_px();
  const int num_rounds = options.outlier_threshold_sigmas > 0 ? 2 : 1;
  for (int round = 0; round < num_rounds; ++round) {
    if (round > 0) {
      std::vector<double> norms;
      for (const View& v : views)
        for (const PointObservation& p : v.points)
          if (const auto r = Residual(cameras[v.camera], poses[v.frame], p)) norms.push_back(r->norm());
      std::nth_element(norms.begin(), norms.begin() + norms.size() / 2, norms.end());
      const double threshold =
          options.outlier_threshold_sigmas * norms[norms.size() / 2] / kRayleighMedianPerSigma;
      for (View& v : views)
        for (PointObservation& p : v.points) {
          const auto r = Residual(cameras[v.camera], poses[v.frame], p);
          p.inlier = r && r->norm() < threshold;
        }
    }
    std::optional<ceres::HuberLoss> huber;
    if (options.huber_px > 0) huber.emplace(options.huber_px);
    ceres::EigenQuaternionManifold quaternion;
    ceres::ProductManifold<ceres::EigenQuaternionManifold, ceres::EuclideanManifold<3>> pose_manifold;
    std::optional<ceres::SubsetManifold> subset;
    if (!options.fix_intrinsics) subset.emplace(kMaxNumIntrinsics, fixed);
    ceres::Problem::Options problem_options;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    std::map<int, bool> frame_used;
    int residuals = 0;
    for (const View& v : views) {
      Camera& c = cameras[v.camera];
      TargetPose& pose = poses[v.frame];
      for (const PointObservation& p : v.points) {
        if (!p.inlier || !Residual(c, pose, p)) continue;
        auto* cost = new ceres::AutoDiffCostFunction<TargetReprojection, 2, kMaxNumIntrinsics, 4, 3, 7>(
            new TargetReprojection{c.model, p.pixel_px, p.point_in_target, aspect[v.camera]});
        problem.AddResidualBlock(cost, huber ? &*huber : nullptr, c.intrinsics.data(),
                                 c.cam_from_world.rotation.coeffs().data(),
                                 c.cam_from_world.translation.data(), pose.pose.data());
        frame_used[v.frame] = true;
        ++residuals;
      }
    }
    auto* ordering = new ceres::ParameterBlockOrdering;
    for (int k = 0; k < num_cameras; ++k) {
      Camera& c = cameras[k];
      if (!problem.HasParameterBlock(c.intrinsics.data())) continue;
      problem.SetManifold(c.cam_from_world.rotation.coeffs().data(), &quaternion);
      if (subset) {
        problem.SetManifold(c.intrinsics.data(), &*subset);
      } else {
        problem.SetParameterBlockConstant(c.intrinsics.data());
      }
      if (k == 0) {
        problem.SetParameterBlockConstant(c.cam_from_world.rotation.coeffs().data());
        problem.SetParameterBlockConstant(c.cam_from_world.translation.data());
      }
      for (double* block : {c.intrinsics.data(), c.cam_from_world.rotation.coeffs().data(),
                            c.cam_from_world.translation.data()})
        ordering->AddElementToGroup(block, 1);
    }
    for (auto& [frame, pose] : poses) {
      if (!frame_used.count(frame)) continue;
      problem.SetManifold(pose.pose.data(), &pose_manifold);
      ordering->AddElementToGroup(pose.pose.data(), 0);
    }
    ceres::Solver::Options solver_options;
    solver_options.linear_solver_type = ceres::DENSE_SCHUR;
    solver_options.linear_solver_ordering.reset(ordering);
    solver_options.max_num_iterations = options.max_iterations;
    solver_options.num_threads = options.num_threads;
    solver_options.function_tolerance = 1e-12;
    solver_options.gradient_tolerance = 1e-14;
    solver_options.parameter_tolerance = 1e-12;
    ceres::Solver::Summary ceres_summary;
    ceres::Solve(solver_options, &problem, &ceres_summary);
    summary.num_iterations += static_cast<int>(ceres_summary.iterations.size());
    for (int k = 0; k < num_cameras; ++k)
      if (aspect[k] > 0) cameras[k].fy_px() = cameras[k].fx_px() * aspect[k];
    if (!ceres_summary.IsSolutionUsable()) return fail("bundle adjustment failed: " + ceres_summary.message);
    summary.num_observations = residuals;
    summary.num_parameters = ceres_summary.num_effective_parameters;
    if (round + 1 == num_rounds) {
      summary.termination = ceres_summary.termination_type == ceres::CONVERGENCE
                                ? Termination::kConverged
                                : Termination::kNoConvergence;
      if (summary.termination == Termination::kNoConvergence) summary.message = ceres_summary.message;
    }
  }
  summary.adjustment_seconds = adjustment_stopwatch.ElapsedS();

  // Figures.
  ReprojectionTally tally(cameras);
  for (const View& v : views) {
    for (const PointObservation& p : v.points) {
      if (const auto r = p.inlier ? Residual(cameras[v.camera], poses[v.frame], p) : std::nullopt) {
        tally.AddInlier(v.camera, p.pixel_px, *r);
      } else {
        tally.AddOutlier(v.camera);
      }
    }
  }
  summary.rms_reprojection_px = tally.RmsPx();
  summary.residual_sigma_px = tally.ResidualSigmaPx(summary.num_parameters);
  for (int k = 0; k < num_cameras; ++k) {
    TargetCameraFigures& f = summary.cameras[k];
    f.num_points += tally.NumPoints(k);
    f.num_outliers += tally.NumOutliers(k);
    f.rms_reprojection_px = tally.RmsPx(k);
    f.coverage = tally.CoverageFraction(k);
    if (f.coverage < 0.5)
      summary.warnings.push_back(f.name + ": the target covered " +
                                 std::to_string(static_cast<int>(16 * f.coverage)) + " of 16 image cells");
    if (f.rms_reprojection_px > options.max_plausible_rms_px) {
      std::ostringstream warning;
      warning.precision(3);
      warning << f.name << ": RMS reprojection " << f.rms_reprojection_px
              << " px, far above a target's corner noise (0.1-0.5 px): check the target's geometry (pattern, "
                 "square size) and its point ids";
      summary.warnings.push_back(warning.str());
    }
  }
  for (Camera& c : cameras) c.cam_from_world.rotation.normalize();
  result.rig.cameras = cameras;
  for (const auto& [frame, pose] : poses) result.world_from_target[frame] = pose.WorldFromTarget();
  for (int k = 0; k < num_cameras; ++k) result.residuals_px.push_back(tally.ResidualNormsPx(k));
  summary.elapsed_s = stopwatch.ElapsedS();
  return result;
}

}  // namespace mocap
