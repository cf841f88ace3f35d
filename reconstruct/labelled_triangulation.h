// reconstruct/labelled_triangulation.h — 3-D trajectories from 2-D points that already carry labels and
// confidences (markerless keypoints such as OpenPose's, or cameras that label on board): no correspondence
// search, the label says which views belong together.
//
// Per frame and label, the views are the take's observations of that label with weight >= min_weight (at
// most one per camera: a camera that lists a label twice in a frame is an error). The point is the
// confidence-weighted DLT (core/triangulation.h TriangulateWeightedDlt: each view's two rows scaled by its
// confidence, as Pose2Sim does; Pagnon et al. 2021). Its mean reprojection error (the mean over the used
// cameras of the pixel distance between the observation and the projection of the point) must be at most
// max_reprojection_px; while it is not, cameras are excluded exhaustively, fewest first: every subset with
// one camera fewer is triangulated and the one with the least mean error is kept when it passes, else two
// fewer, and so on down to min_num_cameras (Pose2Sim's rule, `reproj_error_threshold_triangulation`). A
// label with no passing subset, or seen by fewer than min_num_cameras cameras, is a gap in that frame, not
// a guess. The DLT point is the output (no reprojection refinement), so that the same pixels give the same
// point as that pipeline.
//
// Pixels. With `undistort` the pixels are undistorted with each camera's model (Camera::UndistortPixel) and
// the error is measured against the full projection (Camera::Project); without it the raw pixels are taken
// as pinhole pixels and the error is measured against the pinhole projection (fx, fy, cx, cy only), as
// Pose2Sim's demo does with `undistort_points = false`.
//
// Cost: a label seen by n cameras costs up to 2^n DLTs when nearly every subset fails, which is fine for
// the few cameras of markerless setups; max_num_excluded_cameras bounds it for larger rigs.
#pragma once

#include <string>
#include <vector>

#include "core/camera_rig.h"
#include "core/marker_trajectories.h"
#include "core/observation.h"
#include "core/summary.h"

namespace mocap {

struct LabelledTriangulationOptions {
  double min_weight = 0.3;            // Views with a lower confidence are not used. In [0, 1].
  double max_reprojection_px = 15;    // Largest accepted mean reprojection error of a point, pixels. > 0.
  int min_num_cameras = 2;            // Fewer cameras: a gap. >= 2.
  int max_num_excluded_cameras = -1;  // Most cameras the exclusion may drop from a point; -1: no limit.
  bool undistort = true;              // false: raw pixels with the pinhole part of the camera only.
  void Check() const;                 // Throws std::invalid_argument naming the bad field.
};

// One camera's view of one labelled point.
struct LabelledView {
  int camera = 0;  // Index into the rig's cameras.
  Eigen::Vector2d pixel_px{0, 0};
  double weight = 1;
};

struct LabelledPoint {
  Eigen::Vector3d position_in_world{0, 0, 0};  // Metres.
  double mean_reprojection_px = 0;             // Over `cameras`.
  // The mean over `cameras` of the reprojection error turned to metres at the point's depth (pixels x depth
  // / focal length): the size in the world of the disagreement the pixels show.
  double residual_m = 0;
  CameraSet cameras;  // The cameras kept (rig indices).
};

// The point of one label in one frame from its views (any order, at most one per camera, weights already
// >= min_weight); std::nullopt when no subset of at least min_num_cameras cameras passes.
std::optional<LabelledPoint> TriangulateLabelledPoint(const CameraRig& rig,
                                                      std::span<const LabelledView> views,
                                                      const LabelledTriangulationOptions& options);

struct LabelledTriangulationSummary : StageSummary {
  int num_frames = 0;
  int num_labels = 0;
  long long num_views_used = 0;      // Observations with weight >= min_weight.
  long long num_views_too_weak = 0;  // Observations below min_weight.
  long long num_views_excluded = 0;  // Views dropped by the reprojection rule from points that were kept.
  long long num_points = 0;          // (frame, label) samples triangulated.
  long long num_gaps = 0;            // (frame, label) samples with some view but no accepted point.
  std::string BriefReport() const;
};

struct LabelledTrajectories {
  MarkerTrajectories markers;  // Names = the take's labels; residual_m and cameras set on every sample.
  // mean_reprojection_px[frame * labels + label]: the sample's mean reprojection error, pixels; 0 for a gap.
  std::vector<double> mean_reprojection_px;
  LabelledTriangulationSummary summary;
};

// Triangulates every label of every frame. The take's cameras are mapped onto the rig by name: a take
// camera the rig lacks is a mocap::Error naming it (take_name starts the message); rig cameras the take does
// not list are allowed. An empty take (no frames, no labels, or no labelled observation) is a mocap::Error.
// Unlabelled observations are ignored. The summary fails when no point could be triangulated.
LabelledTrajectories TriangulateLabelledTake(const Take& take, const CameraRig& rig,
                                             const LabelledTriangulationOptions& options,
                                             const std::string& take_name = "take");

}  // namespace mocap
