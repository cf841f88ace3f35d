// reconstruct/track_labelling.h — names for a take's unlabelled trajectories (reconstruct/reconstruction.h)
// from a subject's marker template (reconstruct/template_fit.h SubjectTemplate, fitted on the static trial):
// one trajectory per model marker, made of the tracks that carry its name.
//
// Tracking does not swap identities, so naming happens when a track is born (and again every
// retry_interval_frames while it has no name), and a track keeps its name unless the name was wrong: one
// given at birth beside another marker (two feet crossing) shows when the track and its marker part. So every
// retry_interval_frames, and in every frame with tracks to name, the pose is fitted to the named tracks and a
// track found more than max_named_distance_m from its marker's fitted place over retry_interval_frames or
// more loses its name (for all its frames) and is named again. In a frame with tracks to name:
//  - With at least min_named_for_pose named tracks present, the subject's pose is fitted to them
//    (reconstruct/model_pose_fit.h, from the last fitted pose): the chain carries the named markers' positions
//    to where the others must be, through the joints, so that a marker alone on its segment (an elbow, a
//    wrist) is named as well as one of a rigid cluster.
//  - Otherwise (the first frame, or after most markers were lost) the template is fitted to every point
//    present (reconstruct/template_fit.h, all headings, from the last pose or the static's).
// The tracks to name and the names free for them are then paired by the minimum-cost assignment of squared
// distances between a track's position and a marker's predicted one, within max_marker_distance_m. A name is
// free for a track when no track already carrying it overlaps the track's span of frames (two tracks of one
// name never overlap, so merging them is lossless). Tracks left unnamed (ghosts, reflections, a marker the
// model lacks) are counted and dropped from the output.
//
// A take whose frames hold on average fewer points than min_point_share of the subject's markers is not this
// subject's marker set (another object, a capture of a few markers): the labelling fails rather than give
// the few points the body's names.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/kinematic_model.h"
#include "core/marker_trajectories.h"
#include "core/summary.h"
#include "reconstruct/template_fit.h"

namespace mocap {

struct TrackLabellingOptions {
  double max_marker_distance_m = 0.04;
  double max_named_distance_m = 0.08;  // A named track further from its marker's fitted place: renamed.
  int min_named_for_pose = 10;
  int retry_interval_frames = 12;   // 0.1 s at 120 Hz.
  int num_seed_candidates = 6;      // Frames the first template fit is tried on (the best seeds).
  double min_point_share = 0.5;     // Fewer points per frame than this share of the markers: failed.
  TemplateFitOptions template_fit;  // For frames without enough named tracks; scales are not fitted.
  ModelPoseFitOptions pose;
  void Check() const;  // Throws std::invalid_argument naming the bad field.
};

struct TrackLabellingSummary : StageSummary {
  int num_tracks = 0, num_named_tracks = 0;
  long long num_samples = 0, num_unnamed_samples = 0;  // Track samples in all, and of unnamed tracks.
  int num_pose_fits = 0, num_template_fits = 0;
  int num_names_withdrawn = 0;  // Wrong names taken back (the track then named again or left unnamed).
  double mean_fit_rms_m = 0;    // Of the pose fits.
  std::vector<std::string> never_named;  // Model markers no track was named after.
};

struct TrackLabelling {
  MarkerTrajectories markers;        // The model's markers, in its order.
  std::vector<int> marker_of_track;  // Per input track: the model marker it was named, or -1.
  TrackLabellingSummary summary;
};

// subject: the subject's template (its markers are the names given). start_q: a pose to start the first
// template fit from (empty: the rest pose), such as the static trial's fitted pose.
TrackLabelling LabelTracks(const MarkerTrajectories& tracks, const KinematicModel& subject,
                           const Eigen::VectorXd& start_q, const TrackLabellingOptions& options);

}  // namespace mocap
