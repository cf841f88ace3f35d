#include "calib/wand_calibration.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

#include <ceres/ceres.h>
#include <ceres/product_manifold.h>
#include <ceres/sphere_manifold.h>
#include <opencv2/calib3d.hpp>

#include "calib/camera_resection.h"
#include "calib/reprojection_tally.h"
#include "calib/rig_shape_covariance.h"
#include "core/camera_mapping.h"
#include "core/error.h"
#include "core/stopwatch.h"
#include "core/triangulation.h"
#include "core/units.h"

namespace mocap {

namespace {

// A resection's wand points must lie this far from one line (RMS, relative to the wand's length): more than
// one wand frame, of different directions or positions.
constexpr double kMinResectionLineDistanceOfWandLength = 0.1;
// The resection's RANSAC threshold with nominal intrinsics: a focal length 30% off and an unknown k1 of
// -0.08 misplace points by tens of pixels towards the image's edges, where the pose cannot absorb them;
// the adjustment's rejection rounds that follow, with the focal length free, remove true outliers.
constexpr double kNominalResectionThresholdPx = 50;

// One wand marker seen by one camera.
struct Observation {
  int camera = 0;  // Internal camera index.
  int frame = 0;   // Internal wand-frame index.
  int marker = 0;
  Eigen::Vector2d pixel_px;
  bool inlier = true;
};

// One Ceres block, so that the wand's frame is one independent set for Schur elimination: marker 0's
// position in the world (3), then the unit direction from marker 0 towards marker 2 (3, on the sphere).
struct WandBlock {
  std::array<double, 6> pose{0, 0, 0, 1, 0, 0};
  Eigen::Map<Eigen::Vector3d> origin() { return Eigen::Map<Eigen::Vector3d>(pose.data()); }
  Eigen::Map<Eigen::Vector3d> direction() { return Eigen::Map<Eigen::Vector3d>(pose.data() + 3); }
};

// The OpenCV model's intrinsics (core/camera.h: fx, fy, cx, cy, k1, k2, p1, p2, k3) as Ceres blocks, one per
// group, so that a group is fixed by holding its block and shared by giving every camera the same block.
constexpr int kNumIntrinsicsGroups = 5;  // Focal lengths, principal point, k1 k2, p1 p2, k3.
constexpr std::array<int, kNumIntrinsicsGroups> kGroupOffset = {0, 2, 4, 6, 8};
constexpr std::array<int, kNumIntrinsicsGroups> kGroupSize = {2, 2, 2, 2, 1};
static_assert(kGroupOffset.back() + kGroupSize.back() == kMaxNumIntrinsics);

struct WandReprojection {
  CameraModel model;
  Eigen::Vector2d observed_px;
  double position_m;
  template <typename T>
  bool operator()(const T* focal, const T* principal_point, const T* radial, const T* tangential, const T* k3,
                  const T* rotation, const T* translation, const T* wand, T* residual) const {
    const T intrinsics[kMaxNumIntrinsics] = {focal[0],           focal[1],      principal_point[0],
                                             principal_point[1], radial[0],     radial[1],
                                             tangential[0],      tangential[1], k3[0]};
    const Eigen::Map<const Eigen::Quaternion<T>> q(rotation);
    const Eigen::Map<const Eigen::Matrix<T, 3, 1>> t(translation), o(wand), d(wand + 3);
    const Eigen::Matrix<T, 3, 1> point_in_cam = q * (o + d * T(position_m)) + t;
    if (!(point_in_cam.z() > T(1e-6))) return false;
    const Eigen::Matrix<T, 2, 1> pixel = PixelFromCam(model, intrinsics, point_in_cam);
    residual[0] = pixel[0] - T(observed_px.x());
    residual[1] = pixel[1] - T(observed_px.y());
    return true;
  }
};

// The residual of one observation at the current parameters; std::nullopt when the point is behind the
// camera.
std::optional<Eigen::Vector2d> Residual(const Observation& o, const std::vector<Camera>& cameras,
                                        const std::vector<WandBlock>& wands, const WandGeometry& geometry) {
  Eigen::Vector2d r;
  const Camera& c = cameras[o.camera];
  const WandBlock& w = wands[o.frame];
  const WandReprojection f{c.model, o.pixel_px,
                           geometry.marker_positions_m[o.marker] - geometry.marker_positions_m[0]};
  const double* i = c.intrinsics.data();
  if (!f(i + kGroupOffset[0], i + kGroupOffset[1], i + kGroupOffset[2], i + kGroupOffset[3],
         i + kGroupOffset[4], c.cam_from_world.rotation.coeffs().data(), c.cam_from_world.translation.data(),
         w.pose.data(), r.data()))
    return std::nullopt;
  return r;
}

struct PairPose {
  Rigid3d b_from_a;
  int weight = 0;  // Inlier wand frames.
};

// Relative pose of cameras a and b from their shared wand frames, metric by the wand's length.
std::optional<PairPose> RelativePose(const std::vector<std::array<Eigen::Vector2d, 3>>& xy_a,
                                     const std::vector<std::array<Eigen::Vector2d, 3>>& xy_b,
                                     double threshold, const WandGeometry& geometry) {
  std::vector<cv::Point2d> pa, pb;
  for (std::size_t i = 0; i < xy_a.size(); ++i) {
    for (int m = 0; m < 3; ++m) {
      pa.emplace_back(xy_a[i][m].x(), xy_a[i][m].y());
      pb.emplace_back(xy_b[i][m].x(), xy_b[i][m].y());
    }
  }
  cv::Mat mask;
  const cv::Mat e = cv::findEssentialMat(pa, pb, 1.0, cv::Point2d(0, 0), cv::RANSAC, 0.999, threshold, mask);
  if (e.rows != 3 || e.cols != 3) return std::nullopt;
  cv::Mat r, t;
  const int inliers = cv::recoverPose(e, pa, pb, r, t, 1.0, cv::Point2d(0, 0), mask);
  if (inliers < 8) return std::nullopt;
  Eigen::Matrix3d rotation;
  Eigen::Vector3d translation;
  for (int i = 0; i < 3; ++i) {
    translation[i] = t.at<double>(i);
    for (int j = 0; j < 3; ++j) rotation(i, j) = r.at<double>(i, j);
  }
  const Rigid3d b_from_a = Rigid3d::FromMatrix(rotation, translation);
  // Scale: the median end-to-end wand length at unit baseline.
  std::vector<double> lengths;
  int weight = 0;
  for (std::size_t i = 0; i < xy_a.size(); ++i) {
    bool frame_inlier = true;
    for (int m = 0; m < 3; ++m) frame_inlier = frame_inlier && mask.at<unsigned char>(3 * i + m) != 0;
    if (!frame_inlier) continue;
    ++weight;
    const TriangulationView v0[] = {{Rigid3d(), xy_a[i][0]}, {b_from_a, xy_b[i][0]}};
    const TriangulationView v2[] = {{Rigid3d(), xy_a[i][2]}, {b_from_a, xy_b[i][2]}};
    const auto x0 = TriangulateDlt(v0), x2 = TriangulateDlt(v2);
    if (x0 && x2) lengths.push_back((*x2 - *x0).norm());
  }
  if (lengths.size() < 5) return std::nullopt;
  std::nth_element(lengths.begin(), lengths.begin() + lengths.size() / 2, lengths.end());
  const double median = lengths[lengths.size() / 2];
  if (!(median > 0)) return std::nullopt;
  return PairPose{Rigid3d(b_from_a.rotation, b_from_a.translation * (geometry.LengthM() / median)), weight};
}

// Unit-variance covariances of the cameras' poses in the rig's shape (calib/rig_shape_covariance.h) and of
// their focal lengths, at the solution of a problem (scale them by the residual variance); std::nullopt when
// Ceres finds the problem rank-deficient. Unused cameras get zeros.
struct CameraCovariances {
  RigShapeCovariance shape;      // Of the used cameras, in order.
  std::vector<int> shape_index;  // Per camera, its index in shape; -1 when unused.
  std::vector<double> fx;        // px^2.
};

std::optional<CameraCovariances> ComputeCameraCovariances(ceres::Problem& problem,
                                                          std::vector<Camera>& cameras,
                                                          const std::vector<bool>& used,
                                                          const std::vector<const double*>& focal_blocks,
                                                          int num_threads) {
  ceres::Covariance::Options covariance_options;
  covariance_options.num_threads = num_threads;
  ceres::Covariance covariance(covariance_options);
  auto variable = [&](const double* block) { return !problem.IsParameterBlockConstant(block); };
  std::vector<int> posed;  // Used cameras, in order.
  std::vector<const double*> pose_blocks;
  std::vector<std::pair<const double*, const double*>> blocks;
  for (std::size_t k = 0; k < cameras.size(); ++k) {
    if (!used[k]) continue;
    posed.push_back(static_cast<int>(k));
    const double* q = cameras[k].cam_from_world.rotation.coeffs().data();
    const double* t = cameras[k].cam_from_world.translation.data();
    if (variable(q)) pose_blocks.insert(pose_blocks.end(), {q, t});
    const double* focal = focal_blocks[k];
    const bool listed = std::find(blocks.begin(), blocks.end(), std::pair(focal, focal)) != blocks.end();
    if (variable(focal) && !listed) blocks.push_back({focal, focal});  // Shared blocks once.
  }
  for (std::size_t a = 0; a < pose_blocks.size(); ++a)
    for (std::size_t b = a; b < pose_blocks.size(); ++b) blocks.push_back({pose_blocks[a], pose_blocks[b]});
  if (!covariance.Compute(blocks, &problem)) return std::nullopt;
  const int n = static_cast<int>(posed.size());
  std::vector<Eigen::Matrix<double, 6, 6>> jacobians;  // (w, dC) from Ceres' (d, dt), per used camera.
  std::vector<Rigid3d> poses;
  for (const int k : posed) {
    poses.push_back(cameras[k].cam_from_world);
    jacobians.push_back(RotationAndCentreFromCeresTangent(poses.back()));
  }
  Eigen::MatrixXd joint = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  for (int i = 0; i < n; ++i) {
    const Camera& ci = cameras[posed[i]];
    if (!variable(ci.cam_from_world.rotation.coeffs().data())) continue;
    for (int j = i; j < n; ++j) {
      const Camera& cj = cameras[posed[j]];
      if (!variable(cj.cam_from_world.rotation.coeffs().data())) continue;
      const double* qi = ci.cam_from_world.rotation.coeffs().data();
      const double* ti = ci.cam_from_world.translation.data();
      const double* qj = cj.cam_from_world.rotation.coeffs().data();
      const double* tj = cj.cam_from_world.translation.data();
      Eigen::Matrix<double, 3, 3, Eigen::RowMajor> qq, qt, tq, tt;
      covariance.GetCovarianceBlockInTangentSpace(qi, qj, qq.data());
      covariance.GetCovarianceBlockInTangentSpace(qi, tj, qt.data());
      covariance.GetCovarianceBlockInTangentSpace(ti, qj, tq.data());
      covariance.GetCovarianceBlockInTangentSpace(ti, tj, tt.data());
      Eigen::Matrix<double, 6, 6> tangent;
      tangent << qq, qt, tq, tt;
      const Eigen::Matrix<double, 6, 6> block = jacobians[i] * tangent * jacobians[j].transpose();
      joint.block<6, 6>(6 * i, 6 * j) = block;
      joint.block<6, 6>(6 * j, 6 * i) = block.transpose();
    }
  }
  CameraCovariances out;
  out.shape = RigShapeCovarianceOf(poses, joint);
  out.shape_index.assign(cameras.size(), -1);
  out.fx.assign(cameras.size(), 0);
  for (int i = 0; i < n; ++i) out.shape_index[posed[i]] = i;
  for (const int k : posed) {
    if (!variable(focal_blocks[k])) continue;
    Eigen::Matrix<double, 2, 2, Eigen::RowMajor> ff;  // (fx, fy).
    covariance.GetCovarianceBlock(focal_blocks[k], focal_blocks[k], ff.data());
    out.fx[k] = ff(0, 0);
  }
  return out;
}

std::optional<Eigen::Vector3d> TriangulateMarker(const std::vector<Camera>& cameras,
                                                 const std::vector<const Observation*>& views) {
  std::vector<TriangulationView> tv;
  for (const Observation* o : views) {
    if (const auto v = TriangulationViewOf(cameras[o->camera], o->pixel_px)) tv.push_back(*v);
  }
  return Triangulate(tv);
}

}  // namespace

void WandCalibrationOptions::Check() const {
  wand.Check();
  detection.Check();
  MOCAP_CHECK(nominal_horizontal_fov_deg > 5 && nominal_horizontal_fov_deg < 170,
              "nominal_horizontal_fov_deg must be in (5, 170)");
  MOCAP_CHECK(min_shared_frames >= 5, "min_shared_frames must be >= 5");
  MOCAP_CHECK(min_points_for_intrinsics >= 0, "min_points_for_intrinsics must be >= 0");
  MOCAP_CHECK(ransac_threshold_px > 0, "ransac_threshold_px must be positive");
  for (double t : outlier_thresholds_px) MOCAP_CHECK(t > 0, "outlier_thresholds_px must be positive");
  MOCAP_CHECK(final_threshold_sigmas >= 2, "final_threshold_sigmas must be >= 2");
  MOCAP_CHECK(huber_px > 0, "huber_px must be positive");
  MOCAP_CHECK(max_iterations >= 1, "max_iterations must be >= 1");
  MOCAP_CHECK(num_threads >= 1, "num_threads must be >= 1");
}

Camera NominalCamera(const std::string& name, int width_px, int height_px, double horizontal_fov_deg) {
  Camera c;
  c.name = name;
  c.width_px = width_px;
  c.height_px = height_px;
  c.fx_px() = c.fy_px() = 0.5 * width_px / std::tan(0.5 * horizontal_fov_deg * M_PI / 180);
  c.cx_px() = 0.5 * (width_px - 1);
  c.cy_px() = 0.5 * (height_px - 1);
  return c;
}

std::string WandCalibrationSummary::BriefReport() const {
  std::ostringstream out;
  out.precision(4);
  out << StageSummary::BriefReport("wand calibration") << "\n  " << num_wand_frames << " of " << num_frames
      << " frames with the wand in two or more cameras; RMS reprojection " << rms_reprojection_px
      << " px; wand length " << wand_length_mean_m * 1000 << " +- " << wand_length_sd_m * 1000 << " mm\n";
  for (const CameraCalibrationFigures& c : cameras) {
    out << "  " << c.name << ": " << c.num_points << " points, RMS " << c.rms_reprojection_px << " px, "
        << c.num_outliers << " outliers, coverage " << c.coverage;
    if (c.focal_sd_rel > 0) out << ", focal +- " << c.focal_sd_rel * 100 << "%";
    if (c.centre_sd_m > 0) out << ", centre +- " << c.centre_sd_m * 1000 << " mm";
    out << "\n";
  }
  if (largest_centre_error_median_m > 0)
    out << "  the rig's shape: the largest centre error is " << largest_centre_error_median_m * 1000
        << " mm (median; 95% below " << largest_centre_error_p95_m * 1000 << " mm)\n";
  for (const std::string& w : warnings) out << "  warning: " << w << "\n";
  return out.str();
}

WandCalibration CalibrateWithWand(const Take& wand_take, const CameraRig& initial_rig,
                                  const WandCalibrationOptions& options) {
  options.Check();
  const Stopwatch stopwatch;
  WandCalibration result;
  WandCalibrationSummary& summary = result.summary;
  summary.num_frames = wand_take.num_frames;
  const WandGeometry& geometry = options.wand;

  // Cameras: the take's, in the rig's order.
  const CameraMapping mapping =
      MapTakeOntoRig(wand_take.cameras, initial_rig, "wand take", MissingRigCameras::kAllow);
  std::vector<int> take_to_internal(wand_take.cameras.size(), -1);
  std::vector<Camera> models;
  for (int k = 0; k < initial_rig.NumCameras(); ++k) {
    const int c = mapping.take_from_rig[k];
    if (c < 0) {
      summary.warnings.push_back("camera " + initial_rig.cameras[k].name +
                                 " is not in the wand take: left out");
      continue;
    }
    take_to_internal[c] = static_cast<int>(models.size());
    models.push_back(initial_rig.cameras[k]);
  }
  const int num_cameras = static_cast<int>(models.size());

  // 1. Detection.
  const WandSightings detected = DetectWand(wand_take, geometry, options.detection);
  summary.detection_seconds = stopwatch.ElapsedS();
  std::map<int, std::vector<const WandSighting*>> by_frame;
  for (const WandSighting& s : detected.sightings) by_frame[s.frame].push_back(&s);
  std::vector<Observation> observations;
  std::vector<int> frame_of_wand;  // Take frame of each internal wand frame.
  std::vector<std::map<int, std::array<Eigen::Vector2d, 3>>> xy_by_frame;  // Undistorted, initial intrinsics.
  for (const auto& [frame, sightings] : by_frame) {
    if (sightings.size() < 2) continue;
    const int w = static_cast<int>(frame_of_wand.size());
    frame_of_wand.push_back(frame);
    xy_by_frame.emplace_back();
    for (const WandSighting* s : sightings) {
      const int k = take_to_internal[s->camera];
      std::array<Eigen::Vector2d, 3> xy;
      bool ok = true;
      for (int m = 0; m < 3; ++m) {
        const auto u = models[k].UndistortPixel(s->pixels_px[m]);
        ok = ok && u.has_value();
        if (u) xy[m] = *u;
        observations.push_back({k, w, m, s->pixels_px[m], true});
      }
      if (ok) xy_by_frame.back()[k] = xy;
    }
  }
  summary.num_wand_frames = static_cast<int>(frame_of_wand.size());
  summary.cameras.resize(num_cameras);
  for (std::size_t c = 0; c < wand_take.cameras.size(); ++c) {
    const int k = take_to_internal[c];
    if (k < 0) continue;
    summary.cameras[k].name = models[k].name;
    summary.cameras[k].wand_found = detected.found[c];
    summary.cameras[k].wand_not_found = detected.not_found[c];
    summary.cameras[k].wand_ambiguous = detected.ambiguous[c];
  }
  auto fail = [&](const std::string& message) {
    summary.termination = Termination::kFailed;
    summary.message = message;
    summary.elapsed_s = stopwatch.ElapsedS();
    return result;
  };
  if (num_cameras < 2) return fail("a wand calibration needs two or more cameras");
  if (summary.num_wand_frames < options.min_shared_frames) {
    return fail("the wand was seen by two or more cameras in " + std::to_string(summary.num_wand_frames) +
                " frames; at least " + std::to_string(options.min_shared_frames) + " are needed");
  }

  // 2-4. Pairwise poses, maximum spanning tree from the first camera, chained poses.
  const Stopwatch init_stopwatch;
  std::vector<std::vector<std::optional<PairPose>>> pairs(num_cameras,
                                                          std::vector<std::optional<PairPose>>(num_cameras));
  for (int a = 0; a < num_cameras; ++a) {
    for (int b = a + 1; b < num_cameras; ++b) {
      std::vector<std::array<Eigen::Vector2d, 3>> xa, xb;
      for (const auto& frame : xy_by_frame) {
        const auto ia = frame.find(a), ib = frame.find(b);
        if (ia != frame.end() && ib != frame.end()) xa.push_back(ia->second), xb.push_back(ib->second);
      }
      if (static_cast<int>(xa.size()) < options.min_shared_frames) continue;
      const double threshold = options.ransac_threshold_px / models[a].fx_px();
      pairs[a][b] = RelativePose(xa, xb, threshold, geometry);
      if (pairs[a][b]) {
        pairs[b][a] = PairPose{pairs[a][b]->b_from_a.Inverse(), pairs[a][b]->weight};
      }
    }
  }
  std::vector<Camera> cameras = models;  // Initial intrinsics; poses chained below.
  for (Camera& c : cameras) c.cam_from_world = Rigid3d();
  std::vector<bool> placed(num_cameras, false);
  placed[0] = true;
  for (int added = 1; added < num_cameras; ++added) {
    int best_from = -1, best_to = -1, best_weight = 0;
    for (int a = 0; a < num_cameras; ++a) {
      if (!placed[a]) continue;
      for (int b = 0; b < num_cameras; ++b) {
        if (placed[b] || !pairs[a][b] || pairs[a][b]->weight <= best_weight) continue;
        best_from = a, best_to = b, best_weight = pairs[a][b]->weight;
      }
    }
    if (best_to < 0) break;  // The rest wait for a resection after the first adjustment round.
    cameras[best_to].cam_from_world = pairs[best_from][best_to]->b_from_a * cameras[best_from].cam_from_world;
    placed[best_to] = true;
  }
  auto unplaced_names = [&] {
    std::string names;
    for (int k = 0; k < num_cameras; ++k)
      if (!placed[k]) names += (names.empty() ? "" : ", ") + models[k].name;
    return names;
  };
  auto not_connected = [&] {
    return fail("the camera graph is not connected: " + unplaced_names() + " share fewer than " +
                std::to_string(options.min_shared_frames) + " wand frames (or no consistent pose) with " +
                models[0].name + "'s group, and too few non-collinear wand points for a resection");
  };
  if (std::count(placed.begin(), placed.end(), true) < 2) return not_connected();

  // Initial wand poses: its ends triangulated with the placed cameras' chained poses. Frames that no two
  // placed cameras see wait for a resected camera.
  std::vector<std::vector<const Observation*>> by_wand_marker(3 * summary.num_wand_frames);
  for (const Observation& o : observations) by_wand_marker[3 * o.frame + o.marker].push_back(&o);
  std::vector<WandBlock> wands(summary.num_wand_frames);
  std::vector<bool> wand_ok(summary.num_wand_frames, false);
  auto triangulate_wand = [&](int w) {
    std::array<std::vector<const Observation*>, 3> views;
    for (const int m : {0, 2}) {
      for (const Observation* o : by_wand_marker[3 * w + m])
        if (placed[o->camera]) views[m].push_back(o);
    }
    const auto x0 = TriangulateMarker(cameras, views[0]);
    const auto x2 = TriangulateMarker(cameras, views[2]);
    if (!x0 || !x2 || (*x2 - *x0).norm() < 1e-6) return;
    wands[w].origin() = *x0;
    wands[w].direction() = (*x2 - *x0).normalized();
    wand_ok[w] = true;
  };
  for (int w = 0; w < summary.num_wand_frames; ++w) triangulate_wand(w);
  for (Observation& o : observations) o.inlier = wand_ok[o.frame];
  summary.initialisation_seconds = init_stopwatch.ElapsedS();

  // 4b. Resection of every camera left unplaced, after the first adjustment round of the placed ones: the
  // round's wand poses give the 3-D points of the camera's wand blobs. Its frames that only one placed camera
  // sees are triangulated with it afterwards.
  std::vector<bool> resected(num_cameras, false);
  auto resect_unplaced = [&](const std::vector<bool>& wand_solved) {
    CameraResectionOptions resection;
    resection.min_line_distance_m = kMinResectionLineDistanceOfWandLength * geometry.LengthM();
    for (int k = 0; k < num_cameras; ++k) {
      if (placed[k]) continue;
      std::vector<Eigen::Vector3d> points;
      std::vector<Eigen::Vector2d> xy;
      std::vector<Observation*> used;
      for (Observation& o : observations) {
        if (o.camera != k || !wand_solved[o.frame]) continue;
        const auto u = models[k].UndistortPixel(o.pixel_px);
        if (!u) continue;
        WandBlock& w = wands[o.frame];
        points.push_back(w.origin() + w.direction() * (geometry.marker_positions_m[o.marker] -
                                                       geometry.marker_positions_m[0]));
        xy.push_back(*u);
        used.push_back(&o);
      }
      const double threshold_px =
          options.intrinsics_given ? options.ransac_threshold_px : kNominalResectionThresholdPx;
      resection.ransac_threshold = threshold_px / models[k].fx_px();
      const auto pose = ResectCamera(points, xy, resection);
      if (!pose) continue;
      cameras[k].cam_from_world = pose->cam_from_world;
      placed[k] = resected[k] = true;
      for (std::size_t i = 0; i < used.size(); ++i) used[i]->inlier = pose->inliers[i];
      summary.warnings.push_back(models[k].name + ": placed by resection from " +
                                 std::to_string(pose->num_inliers) + " wand points of " +
                                 std::to_string(points.size()) +
                                 " (too few wand frames shared with any camera for an essential matrix)");
    }
    const std::vector<bool> was_ok = wand_ok;
    for (int w = 0; w < summary.num_wand_frames; ++w)
      if (!wand_ok[w]) triangulate_wand(w);
    for (Observation& o : observations)
      if (!was_ok[o.frame] && wand_ok[o.frame]) o.inlier = true;
  };

  // 5. Bundle adjustment rounds.
  const std::array<bool, kNumIntrinsicsGroups> fixed = {options.fix_focal, options.fix_principal_point,
                                                        options.fix_radial, options.fix_tangential,
                                                        options.fix_radial || !options.refine_k3};
  const std::array<bool, kNumIntrinsicsGroups> shared = {options.share_focal, options.share_principal_point,
                                                         options.share_distortion, options.share_distortion,
                                                         options.share_distortion};
  // The block of group g that camera k's residuals use: the first camera's when the group is shared.
  auto group_block = [&](int k, int g) {
    return cameras[shared[g] ? 0 : k].intrinsics.data() + kGroupOffset[g];
  };
  if (std::any_of(shared.begin(), shared.end(), [](bool s) { return s; })) {
    std::string differ;
    for (const Camera& c : cameras) {
      if (c.width_px != cameras[0].width_px || c.height_px != cameras[0].height_px)
        differ += (differ.empty() ? "" : ", ") + c.name;
    }
    if (!differ.empty())
      return fail("shared intrinsics need one image size; " + differ + " differ from " + cameras[0].name);
  }
  // Shared groups are solved in the first camera's block; every camera gets its values.
  auto spread_shared = [&] {
    for (Camera& c : cameras) {
      for (int g = 0; g < kNumIntrinsicsGroups; ++g) {
        if (shared[g]) std::copy_n(group_block(0, g), kGroupSize[g], c.intrinsics.data() + kGroupOffset[g]);
      }
    }
  };
  spread_shared();
  // A resected camera with few wand points holds given intrinsics at their start: a few frames' wand points
  // determine its pose, not its lens. Nominal ones are solved: held, a principal point some pixels off the
  // image centre turns the camera by as many pixels' angle, zero distortion bends its rays and the other
  // cameras' with them (measured: tenths of a degree, and the others' focal lengths moved by 3 SD), and a
  // focal length 30% off moves it along its optical axis by as much.
  std::vector<bool> held(num_cameras, false);
  auto hold_sparse_intrinsics = [&] {
    for (int k = 0; k < num_cameras; ++k) {
      if (!resected[k]) continue;
      const int points =
          static_cast<int>(std::count_if(observations.begin(), observations.end(), [&](const Observation& o) {
            return o.camera == k && wand_ok[o.frame];
          }));
      if (points >= options.min_points_for_intrinsics) continue;
      held[k] = options.intrinsics_given;
      summary.warnings.push_back(models[k].name + ": " + std::to_string(points) + " wand points, " +
                                 (held[k] ? "intrinsics held at their start"
                                          : "nominal intrinsics solved from them (see its focal SD)"));
    }
  };
  std::optional<CameraCovariances> covariances;
  std::vector<double> thresholds = options.outlier_thresholds_px;
  // Resection needs a round before the final one: without rejection rounds, one that rejects nothing.
  if (thresholds.empty() && unplaced_names() != "")
    thresholds.push_back(std::numeric_limits<double>::infinity());
  thresholds.push_back(0);  // The final round's, from the robust sigma.
  for (std::size_t round = 0; round < thresholds.size(); ++round) {
    const Stopwatch round_stopwatch;
    if (round + 1 == thresholds.size()) {
      std::vector<double> norms;
      for (const Observation& o : observations) {
        if (!o.inlier) continue;
        if (const auto r = Residual(o, cameras, wands, geometry)) norms.push_back(r->norm());
      }
      if (norms.empty()) return fail("no wand observation is left after outlier rejection");
      std::nth_element(norms.begin(), norms.begin() + norms.size() / 2, norms.end());
      thresholds[round] = options.final_threshold_sigmas * norms[norms.size() / 2] / kRayleighMedianPerSigma;
    }
    // The loss and manifolds outlive the problem, which does not own them.
    ceres::HuberLoss loss(options.huber_px);
    ceres::EigenQuaternionManifold quaternion;
    ceres::ProductManifold<ceres::EuclideanManifold<3>, ceres::SphereManifold<3>> wand_manifold;
    ceres::Problem::Options problem_options;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(problem_options);
    std::vector<bool> camera_used(num_cameras, false), wand_used(summary.num_wand_frames, false);
    int residuals = 0;
    for (const Observation& o : observations) {
      if (!o.inlier || !placed[o.camera]) continue;
      if (!Residual(o, cameras, wands, geometry))
        continue;  // Behind the camera at the start: not this round.
      Camera& c = cameras[o.camera];
      WandBlock& w = wands[o.frame];
      auto* cost =
          new ceres::AutoDiffCostFunction<WandReprojection, 2, 2, 2, 2, 2, 1, 4, 3, 6>(new WandReprojection{
              c.model, o.pixel_px, geometry.marker_positions_m[o.marker] - geometry.marker_positions_m[0]});
      const int k = o.camera;
      problem.AddResidualBlock(
          cost, &loss,
          {group_block(k, 0), group_block(k, 1), group_block(k, 2), group_block(k, 3), group_block(k, 4),
           c.cam_from_world.rotation.coeffs().data(), c.cam_from_world.translation.data(), w.pose.data()});
      camera_used[o.camera] = true;
      wand_used[o.frame] = true;
      ++residuals;
    }
    ceres::ParameterBlockOrdering* ordering = new ceres::ParameterBlockOrdering;
    for (int k = 0; k < num_cameras; ++k) {
      if (!camera_used[k]) continue;
      Camera& c = cameras[k];
      problem.SetManifold(c.cam_from_world.rotation.coeffs().data(), &quaternion);
      for (int g = 0; g < kNumIntrinsicsGroups; ++g) {
        double* block = group_block(k, g);
        if (ordering->IsMember(block)) continue;  // Shared, placed already.
        if (fixed[g] || (held[k] && !shared[g])) problem.SetParameterBlockConstant(block);
        ordering->AddElementToGroup(block, 1);
      }
      if (k == 0) {
        problem.SetParameterBlockConstant(c.cam_from_world.rotation.coeffs().data());
        problem.SetParameterBlockConstant(c.cam_from_world.translation.data());
      }
      for (double* block : {c.cam_from_world.rotation.coeffs().data(), c.cam_from_world.translation.data()})
        ordering->AddElementToGroup(block, 1);
    }
    for (int w = 0; w < summary.num_wand_frames; ++w) {
      if (!wand_used[w]) continue;
      problem.SetManifold(wands[w].pose.data(), &wand_manifold);
      ordering->AddElementToGroup(wands[w].pose.data(), 0);
    }
    ceres::Solver::Options solver_options;
    if (options.solver == BundleAdjustmentSolver::kSchur) {
      solver_options.linear_solver_type = ceres::DENSE_SCHUR;
      solver_options.linear_solver_ordering.reset(ordering);
    } else {
      solver_options.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
      delete ordering;
    }
    solver_options.max_num_iterations = options.max_iterations;
    solver_options.num_threads = options.num_threads;
    solver_options.function_tolerance = 1e-10;
    solver_options.parameter_tolerance = 1e-10;
    ceres::Solver::Summary ceres_summary;
    ceres::Solve(solver_options, &problem, &ceres_summary);
    spread_shared();
    summary.num_iterations += static_cast<int>(ceres_summary.iterations.size());
    ++summary.num_rounds;
    summary.round_seconds.push_back(round_stopwatch.ElapsedS());
    if (!ceres_summary.IsSolutionUsable()) return fail("bundle adjustment failed: " + ceres_summary.message);
    summary.num_observations = residuals;
    summary.num_parameters = ceres_summary.num_effective_parameters;
    if (round + 1 == thresholds.size()) {
      summary.termination = ceres_summary.termination_type == ceres::CONVERGENCE
                                ? Termination::kConverged
                                : Termination::kNoConvergence;
      if (summary.termination == Termination::kNoConvergence) summary.message = ceres_summary.message;
      if (options.estimate_uncertainty) {
        const Stopwatch covariance_stopwatch;
        std::vector<const double*> focal_blocks;
        for (int k = 0; k < num_cameras; ++k) focal_blocks.push_back(group_block(k, 0));
        covariances =
            ComputeCameraCovariances(problem, cameras, camera_used, focal_blocks, options.num_threads);
        if (!covariances)
          summary.warnings.push_back("the cameras' covariance is rank-deficient: no uncertainty");
        summary.covariance_seconds = covariance_stopwatch.ElapsedS();
      }
      break;
    }
    // Rejection for the next round: every observation against this round's threshold.
    for (Observation& o : observations) {
      if (!wand_ok[o.frame] || !placed[o.camera]) continue;
      const auto r = Residual(o, cameras, wands, geometry);
      o.inlier = r && r->norm() < thresholds[round];
    }
    if (unplaced_names() != "") {
      resect_unplaced(wand_used);
      if (unplaced_names() != "") return not_connected();
      hold_sparse_intrinsics();
    }
  }

  // Figures of the final round.
  ReprojectionTally tally(models);
  for (const Observation& o : observations) {
    if (const auto r = o.inlier ? Residual(o, cameras, wands, geometry) : std::nullopt) {
      tally.AddInlier(o.camera, o.pixel_px, *r);
    } else {
      tally.AddOutlier(o.camera);
    }
  }
  summary.rms_reprojection_px = tally.RmsPx();
  summary.residual_sigma_px = tally.ResidualSigmaPx(summary.num_parameters);
  for (int k = 0; k < num_cameras; ++k) {
    CameraCalibrationFigures& f = summary.cameras[k];
    f.num_points = tally.NumPoints(k);
    f.num_outliers = tally.NumOutliers(k);
    f.rms_reprojection_px = tally.RmsPx(k);
    f.coverage = tally.CoverageFraction(k);
    if (covariances && covariances->shape_index[k] >= 0) {
      const double sigma = summary.residual_sigma_px;
      const CameraPoseCovariance pose = covariances->shape.Camera(covariances->shape_index[k]);
      f.centre_sd_m = sigma * LargestAxisSd(pose.centre);
      f.rotation_sd_deg = RadToDeg(sigma * LargestAxisSd(pose.rotation));
      f.focal_sd_rel = sigma * std::sqrt(covariances->fx[k]) / cameras[k].fx_px();
    }
    if (f.num_points < 300)
      summary.warnings.push_back(f.name + ": only " + std::to_string(f.num_points) + " wand points");
    if (f.coverage < 0.5)
      summary.warnings.push_back(f.name + ": the wand covered " +
                                 std::to_string(static_cast<int>(16 * f.coverage)) + " of 16 image cells");
  }
  if (covariances) {
    const std::vector<double> largest = covariances->shape.LargestCentreErrorQuantiles({0.5, 0.95});
    summary.largest_centre_error_median_m = summary.residual_sigma_px * largest[0];
    summary.largest_centre_error_p95_m = summary.residual_sigma_px * largest[1];
  }
  for (Camera& c : cameras) c.cam_from_world.rotation.normalize();
  result.rig.cameras = cameras;
  for (int k = 0; k < num_cameras; ++k) result.residuals_px.push_back(tally.ResidualNormsPx(k));
  std::vector<bool> wand_kept(summary.num_wand_frames, false);
  for (const Observation& o : observations) wand_kept[o.frame] = wand_kept[o.frame] || o.inlier;
  for (int w = 0; w < summary.num_wand_frames; ++w) {
    if (!wand_ok[w] || !wand_kept[w]) continue;
    for (const double position_m : geometry.marker_positions_m)
      result.wand_points_m.push_back(wands[w].origin() +
                                     wands[w].direction() * (position_m - geometry.marker_positions_m[0]));
  }
  // Wand length, end to end, triangulated from the inlier views with the final rig.
  std::vector<double> lengths;
  for (int w = 0; w < summary.num_wand_frames; ++w) {
    std::array<std::vector<const Observation*>, 3> views;
    for (const Observation* o : by_wand_marker[3 * w])
      if (o->inlier) views[0].push_back(o);
    for (const Observation* o : by_wand_marker[3 * w + 2])
      if (o->inlier) views[2].push_back(o);
    if (views[0].size() < 2 || views[2].size() < 2) continue;
    const auto x0 = TriangulateMarker(cameras, views[0]), x2 = TriangulateMarker(cameras, views[2]);
    if (x0 && x2) lengths.push_back((*x2 - *x0).norm());
  }
  if (!lengths.empty()) {
    const double mean = std::accumulate(lengths.begin(), lengths.end(), 0.0) / lengths.size();
    double var = 0;
    for (double l : lengths) var += (l - mean) * (l - mean);
    summary.wand_length_mean_m = mean;
    summary.wand_length_sd_m = lengths.size() > 1 ? std::sqrt(var / (lengths.size() - 1)) : 0;
  }
  summary.elapsed_s = stopwatch.ElapsedS();
  return result;
}

}  // namespace mocap
