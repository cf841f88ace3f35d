// core/forward_kinematics.h — segment poses and marker positions of a model in a pose (see kinematic_model.h
// for the chain's definition). Templated on the scalar so the same code serves double and ceres::Jet.
#pragma once

#include <vector>

#include "core/kinematic_model.h"
#include "core/motion.h"
#include "core/rigid3.h"

namespace mocap {

// world_from_segment[j] for every joint j, from the root position and the local rotations (NumJoints() of
// them, the root's first). world_from_segment must hold NumJoints() entries.
template <typename T>
void SegmentPosesInWorld(const KinematicModel& model, const Eigen::Matrix<T, 3, 1>& root_position_in_world,
                         const Eigen::Quaternion<T>* local_rotations, Rigid3<T>* world_from_segment) {
  const Joint& root = model.joint(0);
  world_from_segment[0] =
      Rigid3<T>(root.rest_rotation.cast<T>() * local_rotations[0], root_position_in_world);
  for (int j = 1; j < model.NumJoints(); ++j) {
    const Joint& joint = model.joint(j);
    const Rigid3<T> parent_from_joint(joint.rest_rotation.cast<T>() * local_rotations[j],
                                      joint.offset_in_parent.cast<T>());
    world_from_segment[j] = world_from_segment[joint.parent] * parent_from_joint;
  }
}

// Marker i's world position: world_from_segment[marker.segment] * marker.offset_in_segment.
template <typename T>
Eigen::Matrix<T, 3, 1> MarkerPositionInWorld(const KinematicModel& model, int marker,
                                             const Rigid3<T>* world_from_segment) {
  const Marker& m = model.marker(marker);
  return world_from_segment[m.segment] * m.offset_in_segment.cast<T>();
}

// Convenience forms over a Motion frame (the motion's joints must be the model's, in order: checked).
std::vector<Rigid3d> SegmentPosesInWorld(const KinematicModel& model, const Motion& motion, int frame);
std::vector<Eigen::Vector3d> JointPositionsInWorld(const KinematicModel& model, const Motion& motion,
                                                   int frame);
std::vector<Eigen::Vector3d> MarkerPositionsInWorld(const KinematicModel& model,
                                                    const std::vector<Rigid3d>& world_from_segment);
// Throws std::invalid_argument unless motion.JointNames() equals model.JointNames().
void CheckMotionMatchesModel(const KinematicModel& model, const Motion& motion);

}  // namespace mocap
