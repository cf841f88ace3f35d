// reconstruct/gap_filling.h — filling gaps in labelled 3-D marker trajectories: from the other markers of a
// rigid segment where enough of them are seen, else by a cubic spline through the samples either side.
//
// A gap is a run of missing frames of one marker. FillGaps works per marker in two passes:
//
// 1. Rigid-body fill (when the marker belongs to a rigid group, e.g. the markers of one segment of the
//    model: RigidGroupsFromModel). For a gap of at most max_rigid_gap_frames, the reference frames are the
//    last frame before the gap and the first after it (the marker is present there by definition). In each
//    gap frame, the other group markers present both then and in a reference frame (at least
//    min_rigid_markers of them) give the least-squares rigid transform current_from_reference (Kabsch /
//    Umeyama without scale: S. Umeyama, "Least-squares estimation of transformation parameters between two
//    point patterns", IEEE PAMI 13(4), 1991); the marker is that transform applied to its reference
//    position. With both references the two placements are blended linearly in time (weight of the later
//    reference = (frame - before) / (after - before)), so the fill meets both sides continuously; with one
//    (a gap at the start or end of the take, or too few common markers on one side) that one is used. Gap
//    frames with too few markers stay missing and are left to the spline pass.
// 2. Spline fill of the gaps that remain, of at most max_spline_gap_frames and with present samples on
//    both sides: a natural cubic spline (second derivative zero at the outer knots) through up to
//    spline_support_frames present samples on each side (the contiguous run next to the gap; fewer when the
//    run is shorter), per axis, knots at the frame numbers. Natural rather than not-a-knot because the end
//    conditions sit at the far ends of the support, away from the gap, and with one sample a side the
//    spline degrades gracefully to a straight line. A gap at the start or the end of the take is never
//    extrapolated by the spline.
//
// Every filled sample has `filled` set, no residual and an empty camera set (core/marker_trajectories.h).
// Samples present on input are never changed.
//
// Use after labelling, before an optional filter (reconstruct/trajectory_filter.h):
//   GapFillingOptions options;
//   options.rigid_groups = RigidGroupsFromModel(model);  // Without a model: spline fill only.
//   const GapFillingSummary summary = FillGaps(trajectories, options);
// On the full-body model only head, thorax and pelvis carry four markers (three others to place one from);
// forearms and ankles carry three, so their markers are spline-filled.
#pragma once

#include <string>
#include <vector>

#include "core/kinematic_model.h"
#include "core/marker_trajectories.h"
#include "core/summary.h"

namespace mocap {

// Markers that move together rigidly (the markers of one segment), by name.
struct RigidMarkerGroup {
  std::string name;                       // E.g. the segment's name.
  std::vector<std::string> marker_names;  // Names not in the trajectories are ignored.
};

// One group per segment of the model that carries at least two markers, named after the segment (the
// joint), markers in the model's order.
std::vector<RigidMarkerGroup> RigidGroupsFromModel(const KinematicModel& model);

struct GapFillingOptions {
  // Longest gap the spline fills. 10 frames is 83 ms at 120 Hz: about a tenth of a gait cycle, over which a
  // foot marker's path (accelerations up to ~50 m/s^2 at heel strike) is still close to a cubic; longer
  // gaps are left to the rigid fill or left open rather than guessed (at 120 Hz: 0.1 s).
  int max_spline_gap_frames = 10;
  // Present samples used on each side of a gap (at least 1): 4 a side let the spline follow the curvature of
  // the path without reaching back into a different phase of the motion.
  int spline_support_frames = 4;
  // Rigid fill: on/off, the longest gap it fills, and how many other markers of the group must be present.
  // Three non-collinear points fix a rigid transform; more average the noise.
  bool rigid_fill = true;
  int max_rigid_gap_frames = 240;  // 2 s at 120 Hz: the segment, not the time, carries the information.
  int min_rigid_markers = 3;
  std::vector<RigidMarkerGroup> rigid_groups;  // Empty: spline fill only.

  void Check() const;  // Throws std::invalid_argument naming the bad field.
};

// Per marker: how its gaps went. A gap counts as filled when all its frames were filled; by the rigid fill
// or the spline when one method filled all of it, "mixed" when both took part.
struct MarkerGapFigures {
  std::string marker;
  int gaps_found = 0;  // Runs of missing frames, including those at the start and end of the take.
  int gaps_filled_rigid = 0;
  int gaps_filled_spline = 0;
  int gaps_filled_mixed = 0;
  int gaps_left_too_long = 0;  // Not (wholly) filled: longer than the methods allow, or too few markers.
  int gaps_left_at_ends = 0;   // Not (wholly) filled: at the start or end of the take (never extrapolated).
  int samples_filled_rigid = 0;
  int samples_filled_spline = 0;
  int samples_left = 0;  // Missing after filling.
};

struct GapFillingSummary : StageSummary {
  std::vector<MarkerGapFigures> markers;  // In the trajectories' marker order.
  MarkerGapFigures total;                 // Sums over the markers (marker "").

  std::string BriefReport() const;  // A few lines for the console.
};

// Fills gaps in place. Throws std::invalid_argument when options fail Check(). Always usable (kConverged);
// gaps left open are counted in the summary, not an error.
GapFillingSummary FillGaps(MarkerTrajectories& trajectories, const GapFillingOptions& options);

}  // namespace mocap
