// similarity/pose_features.h — the per-frame quantities that the local cost measures compare: joint positions
// in the world (forward kinematics) and local joint rotations.
//
// Positions are the origins of the joint frames (see core/kinematic_model.h), metres, in the world frame (Y
// up). Rotations are the motion's local rotations (child relative to parent, in the model's rest frame; joint
// 0's is the root's world orientation) as unit quaternions stored (w, x, y, z) per joint, with the sign
// chosen so that w >= 0 (d^q uses |<q, q'>| and is indifferent to the sign; the choice only makes stored
// features reproducible).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/kinematic_model.h"
#include "core/marker_trajectories.h"
#include "core/motion.h"

namespace mocap {

struct PoseFeatures {
  std::vector<std::string> joint_names;
  double frame_rate_hz = 0;
  // Joint positions in the world, metres: num_frames x num_joints each.
  Eigen::MatrixXd x_m, y_m, z_m;
  // Local rotations: num_frames x (4 * num_joints), columns (w, x, y, z) of joint 0, then joint 1, ...
  // Column-major, so one component of one joint over all frames is contiguous (the d^q kernel vectorises over
  // frames).
  Eigen::MatrixXd rotations_wxyz;
  // Per joint: false for joints without rotational freedom (kFixed, e.g. BVH End Sites), whose rotation is
  // always the identity; d^q gives them weight 0 so they do not dilute the measure.
  std::vector<bool> rotates;

  int NumFrames() const { return static_cast<int>(x_m.rows()); }
  int NumJoints() const { return static_cast<int>(joint_names.size()); }
};

// Features of every frame. Throws std::invalid_argument when the motion does not match the model, has no
// frames, or holds a non-finite or non-unit value (the message names the frame and the joint).
PoseFeatures ComputePoseFeatures(const KinematicModel& model, const Motion& motion);

// Labelled 3-D markers as point features for d^p (a point-cloud distance needs no skeleton): one "joint" per
// marker, named as the marker, at its position; no rotations (rotates false, identity rotations), so d^q does
// not apply. Gaps are filled by linear interpolation in time between the nearest measured samples of the same
// marker, and held at the take's ends; a marker never measured in the take is left out. The report counts
// both, for the command to say.
struct MarkerFeatureReport {
  std::vector<std::string> left_out;  // Markers with no sample at all.
  long long filled_samples = 0;       // Missing (frame, marker) samples filled by interpolation.
};
PoseFeatures MarkerPoseFeatures(const MarkerTrajectories& markers, MarkerFeatureReport* report = nullptr);

// Frames [first, first + count).
PoseFeatures SliceFrames(const PoseFeatures& features, int first, int count);
// Every `factor`-th frame starting at 0 (the frame rate divided by factor).
PoseFeatures SubsampleFrames(const PoseFeatures& features, int factor);
// The given joints, in the given order (indices into features.joint_names).
PoseFeatures SelectJoints(const PoseFeatures& features, const std::vector<int>& joints);

// Human-readable differences between two joint lists ("joint 3: 'LeftArm' vs 'LArm'", "only in A: ...");
// empty when they are equal. Cost matrices need equal lists.
std::vector<std::string> JointListMismatch(const std::vector<std::string>& a,
                                           const std::vector<std::string>& b);
// Throws std::invalid_argument listing the mismatch (at most 10 items) unless a and b have the same joints in
// order.
void CheckSameJoints(const PoseFeatures& a, const PoseFeatures& b);

}  // namespace mocap
