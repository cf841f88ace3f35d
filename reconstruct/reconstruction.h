// reconstruct/reconstruction.h — a take's unlabelled 2-D blobs in N calibrated cameras to unlabelled 3-D
// trajectories, frame by frame, as optical systems reconstruct before labelling.
//
// Per frame:
//  1. Tracked markers: each live track predicts its position (constant velocity from its last two samples,
//     carried across a gap) and projects it into every camera; (track, blob) pairs within track_gate_px are
//     assigned per camera nearest first, each blob to one track and each track to one blob per camera. A
//     track's blobs are solved from the prediction (reconstruct/robust_triangulation.h); with
//     min_cameras_tracked views left and within max_prediction_error_m of the prediction, the track goes on;
//     the views dropped go back to the free blobs, and other cameras' free blobs within reprojection_gate_px
//     of the point join it (the prediction lags a fast marker in the cameras it moves across).
//  2. New markers from the free blobs (reconstruct/new_point_search.h), min_cameras_new cameras each: each
//     starts a track, or is the second sample of the nearest track born in the frame before (within
//     max_speed_m_s), which has no velocity to predict with yet.
//     Across a gap the track needs min_cameras_new views, as a new marker does.
//  3. A track unseen for more than max_gap_frames frames ends (one of a single sample, with no velocity yet,
//     when the next frame misses it); a marker that comes back later starts a new track (labelling joins
//     them).
// Blobs no point claimed (ghosts, reflections, markers seen by too few cameras) are counted per camera.
#pragma once

#include <vector>

#include "core/camera_rig.h"
#include "core/marker_trajectories.h"
#include "core/observation.h"
#include "core/summary.h"
#include "reconstruct/new_point_search.h"

namespace mocap {

struct ReconstructionOptions {
  NewPointSearchOptions new_points;  // Includes the triangulation options every point uses.
  double track_gate_px = 4.0;
  int min_cameras_tracked = 2;
  double max_prediction_error_m = 0.02;
  int max_gap_frames = 10;
  double max_speed_m_s = 8;  // Of a marker: how far a new track's second sample may be from its first.
  // Off: no prediction; every frame from the new-point search alone, each point continuing the nearest track
  // of the frame before within max_speed_m_s (the plain reference of mocap bench reconstruct).
  bool use_tracking = true;
  void Check() const;
};

struct ReconstructionCameraFigures {
  std::string name;
  long long blobs = 0, used = 0;  // Blobs of the take, and those a point used.
};

struct ReconstructionSummary : StageSummary {
  int num_frames = 0;
  int num_tracks = 0;                // Trajectories written.
  long long num_points = 0;          // Marker samples (track-frames).
  long long num_tracked_points = 0;  // Of those, continued from a prediction.
  long long num_near_parallel = 0;   // Points whose rays meet at less than min_ray_angle_deg.
  long long num_not_undistorted = 0;
  double mean_residual_m = 0, mean_reprojection_px = 0;
  double mean_cameras_per_point = 0;
  std::vector<ReconstructionCameraFigures> cameras;   // In the rig's order.
  double tracked_seconds = 0, new_point_seconds = 0;  // Time in each step, all frames.
  std::string BriefReport() const;
};

struct Reconstruction {
  MarkerTrajectories trajectories;  // One unlabelled marker per track ("T0001", ... in order of birth).
  // For every observation of the take, the track (marker index) whose point used it; -1 when none did.
  std::vector<int> track_of_observation;
  ReconstructionSummary summary;
};

// The take's cameras are mapped onto the rig by name (core/camera_mapping.h; an unknown camera is an error);
// frame rate from the take.
Reconstruction ReconstructTake(const Take& take, const CameraRig& rig, const ReconstructionOptions& options);

}  // namespace mocap
