// calib/wand_calibration.h — every camera of a rig from one wave of a calibration wand through the volume,
// the way optical labs calibrate (Vicon, Qualisys, OptiTrack).
//
// Method:
//  1. Wand detection in every camera frame (calib/wand_detection.h).
//  2. Initial intrinsics: the given ones, or from the image size and a nominal field of view (no distortion).
//  3. Relative pose of every camera pair that shares enough wand frames: essential matrix by RANSAC on
//     undistorted points (OpenCV findEssentialMat / recoverPose), metric scale from the wand's length.
//  4. A camera graph weighted by shared frames; its maximum spanning tree from the first camera; poses
//  chained
//     along the tree. The first camera's frame is the world until a world frame is set (calib/world_frame.h).
//  4b. A camera the tree does not reach (it shares fewer than min_shared_frames wand frames with every other
//     camera) is placed after the first adjustment round of the others, by resection
//     (calib/camera_resection.h) from its wand blobs and that round's wand poses; it needs 6 or more wand
//     points off one line (two or more wand frames), and the summary warns that it was placed so. With
//     fewer than min_points_for_intrinsics points it holds given intrinsics at their start; nominal ones,
//     which would bias it held, are solved from those points (its focal and centre SDs say how well); the
//     summary says which.
//  5. Bundle adjustment with Ceres of all cameras at once: intrinsics (fx, fy, cx, cy, k1, k2, p1, p2, k3;
//     each group can be fixed or shared by all cameras), extrinsics (the first camera fixed: the gauge), and per frame the wand as a
//     rigid body of known geometry (first marker's position and a unit direction, on Ceres' sphere manifold),
//     Huber loss, Schur elimination of the wand poses. Rounds of outlier rejection with shrinking thresholds
//     in pixels, then a last one at 5 robust standard deviations (for 2-D Gaussian errors the norm's median
//     is 1.1774 sigma, and 5 sigma keeps all but 4e-6 of the inliers).
// Frames where the wand is seen by fewer than two cameras are not used.
//
// Failure is an outcome, not an exception: a disconnected camera graph (cameras that share too few wand
// frames with the rest and cannot be resected either), too few wand frames, or a diverged adjustment give
// a summary with kFailed and a message naming the cameras; the summary's figures say how good a usable rig
// is.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "calib/wand_detection.h"
#include "core/camera_rig.h"
#include "core/observation.h"
#include "core/summary.h"

namespace mocap {

// The linear solver of each bundle-adjustment round.
enum class BundleAdjustmentSolver {
  kSchur,        // Dense Schur complement with the wand poses eliminated first (the reduced camera system).
  kPlainSparse,  // The same problem by sparse normal Cholesky, no elimination ordering: the plain reference.
};

struct WandCalibrationOptions {
  WandGeometry wand;
  WandDetectionOptions detection;
  double nominal_horizontal_fov_deg = 60;  // Initial focal length when no intrinsics are given.
  bool intrinsics_given = false;           // The initial rig's intrinsics are measured, not nominal.
  bool fix_focal = false, fix_principal_point = false, fix_radial = false, fix_tangential = false;
  // One value for all cameras (identical cameras and lenses; they must share one image size), solved from
  // every camera's views: focal lengths, principal point, distortion (k1, k2, p1, p2, k3). A shared group
  // can also be fixed.
  bool share_focal = false, share_principal_point = false, share_distortion = false;
  bool refine_k3 = false;      // k3 is fixed (at its initial value) unless this is set.
  int min_shared_frames = 15;  // A camera pair that shares fewer wand frames gives no initial pose.
  // A camera placed by resection with fewer wand points holds given intrinsics at their start (4b above).
  int min_points_for_intrinsics = 100;
  double ransac_threshold_px = 3;  // Of the essential-matrix RANSAC, in pixels at the nominal focal length.
  std::vector<double> outlier_thresholds_px = {20, 8, 4};  // Rejection rounds before the final one.
  double final_threshold_sigmas = 5;
  double huber_px = 2;
  int max_iterations = 100;          // Per round.
  bool estimate_uncertainty = true;  // Covariance of the cameras at the solution (CameraCalibrationFigures).
  BundleAdjustmentSolver solver = BundleAdjustmentSolver::kSchur;
  int num_threads = 1;
  void Check() const;  // Throws std::invalid_argument naming the bad field.
};

struct CameraCalibrationFigures {
  std::string name;
  int num_points = 0;    // Wand marker observations used (inliers) in the final adjustment.
  int num_outliers = 0;  // Rejected observations.
  double rms_reprojection_px = 0;
  double coverage = 0;  // Share of the 4x4 image cells holding at least one used point.
  int wand_found = 0, wand_not_found = 0, wand_ambiguous = 0;  // Camera frames, from detection.
  // Standard deviations that the noise leaves, from the final adjustment's covariance scaled by the residual
  // variance: the largest axis of the centre's error ellipsoid and of the orientation's, in the rig's shape
  // (calib/rig_shape_covariance.h: relative to the other cameras, which a world frame then places; the
  // errors left after the best rigid alignment of the centres with a reference rig), and the focal length's
  // relative to it; 0 when not estimated.
  double centre_sd_m = 0, rotation_sd_deg = 0, focal_sd_rel = 0;
};

struct WandCalibrationSummary : StageSummary {
  int num_frames = 0;       // Of the take.
  int num_wand_frames = 0;  // Frames with the wand seen by two or more cameras (used).
  int num_rounds = 0;       // Bundle-adjustment rounds.
  int num_iterations = 0;   // Ceres iterations, all rounds.
  // All cameras, inliers of the final round: the RMS of the error's norm (OpenCV's convention), and the
  // per-axis noise it implies, sqrt(sum |r|^2 / (2 n - p)) for n points and p free parameters.
  double rms_reprojection_px = 0;
  double residual_sigma_px = 0;
  int num_observations = 0, num_parameters = 0;  // Residual pairs and free parameters of the final round.
  double wand_length_mean_m = 0, wand_length_sd_m = 0;  // End to end, triangulated with the final rig.
  // The rig's shape (calib/rig_shape_covariance.h): the largest centre error over the cameras that the noise
  // leaves, its median and 95th percentile, from the final adjustment's covariance (0 when not estimated). A
  // world frame adds its own placement of the whole rig.
  double largest_centre_error_median_m = 0, largest_centre_error_p95_m = 0;
  std::vector<CameraCalibrationFigures> cameras;  // In the rig's order.
  std::vector<double> round_seconds;              // Wall time of each adjustment round.
  double detection_seconds = 0, initialisation_seconds = 0;
  double covariance_seconds = 0;  // Of the uncertainty estimate, after the last round.

  std::string BriefReport() const;  // A few lines: overall, then one per camera.
};

struct WandCalibration {
  CameraRig rig;  // In the first camera's frame; usable only when summary.IsUsable().
  // For figures, filled when the adjustment ran: the norm of every final-round inlier's reprojection error
  // per camera of rig (px), and the solved marker positions of every wand frame that kept an inlier, in
  // rig's frame (metres, one per wand marker and frame).
  std::vector<std::vector<float>> residuals_px;
  std::vector<Eigen::Vector3d> wand_points_m;
  WandCalibrationSummary summary;
};

// initial_rig names the cameras (a take camera missing from it is an error naming it), their image sizes and
// initial intrinsics (nominal unless options.intrinsics_given); its poses are ignored.
WandCalibration CalibrateWithWand(const Take& wand_take, const CameraRig& initial_rig,
                                  const WandCalibrationOptions& options);

// A camera with nominal intrinsics for an image size: principal point at the centre, fx = fy from the
// horizontal field of view, no distortion, identity pose.
Camera NominalCamera(const std::string& name, int width_px, int height_px, double horizontal_fov_deg);

}  // namespace mocap
