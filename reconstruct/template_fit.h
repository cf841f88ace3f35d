// reconstruct/template_fit.h — a model's marker template fitted to an unlabelled cloud of 3-D points: pose,
// segment scales and the assignment of points to markers together, as labelling starts from a static trial
// (or from the first frame of a take).
//
// An iterative closest point over the articulated model, from several headings:
//  1. Start: the start pose (the rest pose, or a given one) turned about the vertical (Y) by each of
//     num_heading_starts headings and moved so that its markers' centroid is the cloud's; with
//     fit_segment_scales, every segment scaled by the ratio of the cloud's height (vertical extent) to the
//     template markers' (a subject is taller or shorter than the template as a whole).
//  2. Rounds: markers and points are paired by the minimum-cost assignment (reconstruct/optimal_assignment.h)
//     of squared distances, pairs farther than a gate left unpaired; the pose (and, in the later half of the
//     rounds, the segment scales) is fitted to the pairs (reconstruct/model_pose_fit.h). The gate shrinks
//     geometrically from initial_gate_m to max_marker_distance_m over the rounds, so that the first rounds
//     can pull a limb in from far and the last ones pair only what fits.
//  3. Every start runs num_screening_rounds rounds and is scored at the gate reached; the num_kept_starts
//     best run the remaining rounds. The start with the lowest sum of min(d^2, max_marker_distance_m^2) over the markers wins (a marker
//     without a point costs the gate): the heading that explains most markers best.
// A marker whose final point is farther than max_marker_distance_m (or that has none) is unplaced.
//
// Robust to: a subject whose segments differ from the template by +-10% (the scales absorb it) and whose
// markers sit up to 2 cm from the template's places (inside the gate), missing points, and extra points
// (ghosts: they stay unpaired).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/kinematic_model.h"
#include "core/marker_trajectories.h"
#include "reconstruct/model_pose_fit.h"

namespace mocap {

struct TemplateFitOptions {
  int num_heading_starts = 8;  // Headings 360 / n degrees apart, the first the start pose's own.
  int num_rounds = 10;
  int num_screening_rounds = 3;  // Every heading runs these; the num_kept_starts best go on (step 3).
  int num_kept_starts = 2;
  double initial_gate_m = 0.3;
  double max_marker_distance_m = 0.04;  // Template misplacement (2 cm) plus fit error, with margin.
  bool fit_segment_scales = false;
  ModelPoseFitOptions pose;  // Its fit_segment_scales is set by the rounds.
  void Check() const;        // Throws std::invalid_argument naming the bad field.
};

struct TemplateFit {
  Eigen::VectorXd q;                  // The fitted pose.
  std::vector<double> segment_scale;  // Per joint (all 1 unless fitted).
  std::vector<int> point_of_marker;   // Per marker: index into the cloud, or -1 when unplaced.
  std::vector<double> distance_m;     // Per marker: to its point, NaN when unplaced.
  double rms_m = 0;                   // Over placed markers.
  std::vector<std::string> unplaced;  // Names of the unplaced markers, in model order.
};

// start_q: the pose to start from (empty: the model's rest pose, core/configuration.h Neutral). Throws
// std::invalid_argument on a start of the wrong size or an empty cloud.
TemplateFit FitTemplateToCloud(const KinematicModel& model, const std::vector<Eigen::Vector3d>& cloud,
                               const Eigen::VectorXd& start_q, const TemplateFitOptions& options);

// Per-point means of tracks that stand still (a static trial's reconstruction: one marker may be several
// tracks after a dropout): every track's mean position, tracks whose means are within merge_distance_m merged
// into one point (the mean of their samples). tracks_of_point lists, per point, the tracks it merged.
struct StaticCloud {
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<int>> tracks_of_point;
};
StaticCloud StaticCloudFromTracks(const MarkerTrajectories& tracks, double merge_distance_m = 0.01);

// The subject's template: the model scaled by the fit's segment scales, with each placed marker moved to
// where the fit saw it (its point, in its segment's frame at the fitted pose); unplaced markers keep the
// scaled template's offsets.
KinematicModel SubjectTemplate(const KinematicModel& model, const std::vector<Eigen::Vector3d>& cloud,
                               const TemplateFit& fit);

}  // namespace mocap
