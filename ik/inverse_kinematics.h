// ik/inverse_kinematics.h — joint angles for every frame of a labelled marker take (ik/pose_solver.h per
// frame), as OpenSim's IK tool does, but warm-started and in parallel over fixed chunks of frames.
//
// Markers are matched to the model's by name; model markers the take lacks are never targets (listed in the
// summary's warnings), take markers the model lacks are ignored (counted). Per chunk of chunk_frames frames
// (fixed boundaries, so the result does not depend on the number of threads):
//  1. The chunk's first frame starts from an initial pose: the root placed by the rigid fit (Kabsch) of the
//     root segment's markers at rest onto their targets, every other joint at rest; with fewer than three root
//     markers in that frame, of all its markers (counted as a fallback). Then solved with init_iterations.
//  2. Every next frame starts from the one before (warm start), with an optional prior toward it
//     (smoothness_sd_rad per angular entry, smoothness_sd_m per linear one, per frame).
//  3. A frame with more than reinitialise_outliers markers beyond three robust scales after its solve is
//     solved again from the initial pose of step 1, and the solution of lower cost kept (counted): a warm
//     start that fell into a wrong minimum (a limb flipped after a gap) does not carry on, while a frame
//     with a mislabelled marker or two (outliers the robust loss already discounts) is not re-solved.
// Before solving, a marker's sample that jumps is left out of its frame (counted): one that lies more than
// max_marker_jump_m from both the straight-line extrapolations of its own two samples before and its two
// after (a label swapped for a frame; true motion departs from the line by its acceleration times the frame
// interval squared, 3.5 mm at 50 m/s^2 and 120 Hz). A marker alone on a joint (a finger) cannot be told
// from a wrong label by the fit itself.
// The model's coordinate tasks (OpenSim's IKCoordinateTask: a coordinate held near its default or a given
// value with a weight) join every frame's cost as w (q_c - value)^2, in the markers' units (m^2).
// A frame with fewer than three targets is not solved: it keeps the pose before it and is counted.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/kinematic_model.h"
#include "core/marker_trajectories.h"
#include "core/motion.h"
#include "core/summary.h"
#include "ik/pose_solver.h"

namespace mocap {

struct InverseKinematicsOptions {
  PoseSolverOptions solver;
  int init_iterations = 100;
  double smoothness_sd_rad = 0;  // Per frame; 0: no temporal prior.
  double smoothness_sd_m = 0;
  // A prior toward the rest pose on every non-root angle, radians; 0: none. It holds the angles the markers
  // barely see (the axial rotation of a clavicle under its shoulder, a segment without markers) near rest
  // instead of letting noise move them.
  double rest_prior_sd_rad = 0.5;
  int reinitialise_outliers = 3;
  double max_marker_jump_m = 0.02;  // <= 0: no jump check.
  int chunk_frames = 256;
  int num_threads = 0;  // 0: all cores (or MOCAP_THREADS, core/parallel.h).
  void Check() const;   // Throws std::invalid_argument naming the bad field.
};

struct FrameIkFigures {
  double rms_m = 0, max_m = 0;
  int worst_marker = -1;  // Model marker index; -1 when the frame was not solved.
  int num_targets = 0;
  int iterations = 0;
  int num_dropped = 0;  // Targets the solver left out (ik/pose_solver.h outlier_distance_m).
  bool solved = false, reinitialised = false;
};

struct InverseKinematicsSummary : StageSummary {
  int num_frames = 0, num_solved = 0, num_reinitialised = 0, num_root_fallbacks = 0;
  int num_unused_take_markers = 0;           // Take markers the model lacks.
  long long num_jumps_left_out = 0;          // Samples left out as jumps.
  long long num_far_left_out = 0;            // Targets the solver left out beyond its outlier distance.
  std::vector<std::string> markers_missing;  // Model markers the take lacks.
  double rms_m = 0;                          // Over all solved frames' markers.
  double max_m = 0;
  double mean_iterations = 0;
  std::string BriefReport() const;
};

struct InverseKinematics {
  Motion motion;                       // The model's joints, one frame per take frame.
  std::vector<Eigen::VectorXd> q;      // The configuration per frame.
  std::vector<FrameIkFigures> frames;  // Per frame.
  InverseKinematicsSummary summary;
};

InverseKinematics SolveInverseKinematics(const KinematicModel& model, const MarkerTrajectories& markers,
                                         const InverseKinematicsOptions& options);

// The model's marker targets of one frame, by the name map of SolveInverseKinematics (model marker -> take
// marker index, -1 when absent).
std::vector<int> TakeMarkerOfModelMarker(const KinematicModel& model, const MarkerTrajectories& markers);

// The initial pose of step 1 for one frame's targets (empty optional: fewer than three targets at all).
// *root_fallback is set when fewer than three root markers were present.
std::optional<Eigen::VectorXd> InitialPose(const KinematicModel& model,
                                           const std::vector<std::optional<Eigen::Vector3d>>& targets,
                                           bool* root_fallback);

}  // namespace mocap
