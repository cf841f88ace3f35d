// calib/target_calibration.h — every camera of a rig from views of a calibration target with identified
// points (chessboard or ChArUco corners, a marker frame; calib/target_observations.h), the way
// laboratories calibrate machine-vision cameras (Zhang 2000; OpenCV calibrateCamera / stereoCalibrate).
//
// Method:
//  1. Views: a camera's observations of one frame, used when they hold at least min_points_per_view points
//     of the target, not all near one line.
//  2. Intrinsics per camera: OpenCV calibrateCamera (Zhang's method, then its Levenberg-Marquardt) over the
//     camera's views when it has min_views_for_intrinsics or more and the intrinsics are not given; else the
//     initial rig's intrinsics (nominal or measured) are the start. A non-planar target needs the initial
//     intrinsics as calibrateCamera's guess.
//  3. The camera's pose relative to the target in every view: solvePnP with those intrinsics.
//  4. A camera graph: two cameras are joined when they saw the target in the same frame, weighted by the
//     number of such frames; its maximum spanning tree from the first camera, the relative pose of each tree
//     edge from the shared frame whose pose best predicts the other shared frames (median reprojection
//     error), poses chained along the tree. The first camera's frame is the world.
//  5. Bundle adjustment with Ceres of everything at once, as calibrateCamera does for one camera: every
//     camera's intrinsics (fx, fy, cx, cy, k1, k2, p1, p2, k3; groups can be fixed) and pose (the first
//     camera fixed: the gauge), and one target pose per frame (quaternion on Ceres' EigenQuaternionManifold
//     and translation), the target poses eliminated by Schur complement. Plain least squares by default
//     (OpenCV's objective; its optimum is calibrateCamera's for one camera), optionally a Huber loss and one
//     round of outlier rejection at outlier_threshold_sigmas robust standard deviations.
// Frames seen by one camera only still inform that camera's intrinsics.
//
// Failure is an outcome, not an exception: a camera with no usable view, a camera that shares no frame with
// the others (the graph is not connected), or a diverged adjustment give a summary with kFailed and a
// message naming the cameras. Observations of a point id the target lacks are a mocap::Error naming it.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "calib/target_observations.h"
#include "core/camera_rig.h"
#include "core/rigid3.h"
#include "core/summary.h"

namespace mocap {

struct TargetCalibrationOptions {
  int min_points_per_view = 6;  // A view with fewer target points is not used.
  // Nor is one whose points lie near one line (a row of a board cut by the image border): the second
  // principal standard deviation of their spread under this share of the first. Such a view fixes no pose,
  // and calibrateCamera's homographies fail on it.
  double min_view_spread = 0.1;
  int min_views_for_intrinsics = 3;  // Fewer views: calibrateCamera does not run for that camera.
  bool intrinsics_given = false;     // The initial rig's intrinsics are measured: start from them.
  bool fix_intrinsics = false;       // Hold every camera's intrinsics at their initial values.
  bool fix_aspect_ratio = false;     // Hold fy / fx at its initial value (OpenCV CALIB_FIX_ASPECT_RATIO).
  bool fix_principal_point = false, fix_tangential = false;
  bool fix_k3 = false;                  // Hold k3 at its initial value (OpenCV CALIB_FIX_K3).
  double huber_px = 0;                  // 0: plain least squares; else a Huber loss of this scale.
  double outlier_threshold_sigmas = 0;  // 0: no rejection; else one more round without the points
                                        // farther than this many robust standard deviations.
  int max_iterations = 100;
  // A camera whose final RMS exceeds this is named in a warning: detected corners are good to 0.1-0.5 px,
  // so an RMS of pixels means the target's geometry or its point ids do not match what the cameras saw.
  double max_plausible_rms_px = 1;
  int num_threads = 1;
  void Check() const;  // Throws std::invalid_argument naming the bad field.
};

struct TargetCameraFigures {
  std::string name;
  int num_views = 0;     // Frames with a usable view of the target.
  int num_points = 0;    // Observations used (inliers) in the final adjustment.
  int num_outliers = 0;  // Rejected observations (and those of unusable views).
  double rms_reprojection_px = 0;
  double coverage = 0;                 // Share of the 4x4 image cells holding at least one used point.
  bool intrinsics_from_views = false;  // calibrateCamera ran for this camera.
  double initial_rms_px = 0;           // calibrateCamera's own RMS (0 when it did not run).
};

struct TargetCalibrationSummary : StageSummary {
  int num_frames = 0;         // Distinct frames with at least one usable view.
  int num_views = 0;          // Usable (camera, frame) views.
  int num_shared_frames = 0;  // Frames seen by two or more cameras.
  int num_iterations = 0;     // Ceres iterations, all rounds.
  // All cameras, inliers of the final round: the RMS of the error's norm per point (OpenCV's convention),
  // and the per-axis noise it implies, sqrt(sum |r|^2 / (2 n - p)) for n points and p free parameters.
  double rms_reprojection_px = 0;
  double residual_sigma_px = 0;
  int num_observations = 0, num_parameters = 0;  // Points and free parameters of the final round.
  std::vector<TargetCameraFigures> cameras;      // In the rig's order.
  double initialisation_seconds = 0, adjustment_seconds = 0;

  std::string BriefReport() const;  // A few lines: overall, then one per camera.
};

struct TargetCalibration {
  CameraRig rig;                             // In the first camera's frame; usable when summary.IsUsable().
  std::map<int, Rigid3d> world_from_target;  // Per used frame.
  // For figures: the norm of every final-round inlier's reprojection error per camera of rig (px).
  std::vector<std::vector<float>> residuals_px;
  TargetCalibrationSummary summary;
};

// initial_rig names the cameras (an observed camera missing from it is a mocap::Error naming it),
// their image sizes and initial intrinsics; its poses are ignored. Rig cameras never observed are left out
// with a warning. The calibrated rig keeps initial_rig's order.
TargetCalibration CalibrateWithTarget(const TargetObservations& observations, const CalibrationTarget& target,
                                      const CameraRig& initial_rig, const TargetCalibrationOptions& options);

}  // namespace mocap
