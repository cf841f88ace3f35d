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
//
// Merged blobs: two markers close in one camera's image make one blob, larger than either, whose centroid
// lies between them (sim/observation_synthesis.h merges at the area-weighted centroid, diameter the square
// root of the sum of squares). When the take carries diameter_px, every blob a point claims is compared with
// the diameter a marker of marker_diameter_m would have at the point's depth in that camera (fx * diameter /
// depth, the pinhole model without distortion); beyond merged_diameter_factor times that the blob is flagged
// merged and the point is solved again without its flagged blobs, as long as the views left still make a
// point (the step's camera minimum); otherwise the flagged blobs stay in its solve (ObservationUse::
// kMergedUsed). A flagged blob stays claimed by its point either way: set free, it could only serve the
// blob's other marker, which would flag it too, or a ghost.
#pragma once

#include <cstdint>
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
  // Merged blobs (see above). The diameter of the markers, metres: the simulator's default and that of
  // data/models/fullbody.json.
  double marker_diameter_m = 0.014;
  // A blob larger than this times the expected marker diameter is flagged merged. A single marker's blob is
  // 1x (the point's depth error of ~1e-4 relative changes nothing), two equal markers merge to sqrt(2) =
  // 1.414x; 1.2 lies between with room for a measured diameter's error (a detected 5 px blob's area is
  // known to a few percent) and still flags a partner of 0.66 of the marker's own diameter (sqrt(1 +
  // 0.66^2) = 1.2), smaller partners shifting the centroid by at most 0.3 of their distance.
  double merged_diameter_factor = 1.2;
  void Check() const;
};

struct ReconstructionCameraFigures {
  std::string name;
  long long blobs = 0, used = 0;  // Blobs of the take, and those in the solve of a point.
  long long merged = 0;           // Blobs flagged merged (in a point's solve or not).
  long long rejected = 0;         // Blobs no point claimed (ObservationUse::kUnused).
};

struct ReconstructionSummary : StageSummary {
  int num_frames = 0;
  int num_tracks = 0;                // Trajectories written.
  long long num_points = 0;          // Marker samples (track-frames).
  long long num_tracked_points = 0;  // Of those, continued from a prediction.
  long long num_near_parallel = 0;   // Points whose rays meet at less than min_ray_angle_deg.
  long long num_not_undistorted = 0;
  long long num_merged_left_out = 0;  // Flagged merged blobs a point was solved without.
  long long num_merged_used = 0;      // Flagged merged blobs kept in a solve (too few views otherwise).
  double mean_residual_m = 0, mean_reprojection_px = 0;
  double mean_cameras_per_point = 0;
  std::vector<ReconstructionCameraFigures> cameras;   // In the rig's order.
  double tracked_seconds = 0, new_point_seconds = 0;  // Time in each step, all frames.
  std::string BriefReport() const;
};

// What became of an observation.
enum class ObservationUse : std::uint8_t {
  kUnused,         // No point claimed it (a ghost, a reflection, a marker seen by too few cameras).
  kUsed,           // In the solve of its point.
  kMergedLeftOut,  // Flagged merged: claimed by its point, which was solved without it.
  kMergedUsed,     // Flagged merged, but kept in its point's solve: too few views without it.
};
const char* ObservationUseName(ObservationUse use);  // "unused", "used", "merged_left_out", "merged_used".

struct Reconstruction {
  MarkerTrajectories trajectories;  // One unlabelled marker per track ("T0001", ... in order of birth).
  // For every observation of the take, the track (marker index) whose point used it or claimed it as merged;
  // -1 when none did.
  std::vector<int> track_of_observation;
  std::vector<ObservationUse> use_of_observation;  // For every observation of the take.
  ReconstructionSummary summary;
};

// The take's cameras are mapped onto the rig by name (core/camera_mapping.h; an unknown camera is an error);
// frame rate from the take.
Reconstruction ReconstructTake(const Take& take, const CameraRig& rig, const ReconstructionOptions& options);

}  // namespace mocap
