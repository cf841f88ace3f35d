// core/forward_kinematics.h — segment poses and marker positions of a model in a pose (see kinematic_model.h
// for the chain's definition). Templated on the scalar so the same code serves double and ceres::Jet.
//
// Two forms of a pose: a configuration q (kinematic_model.h lists its layout; what solvers use) and a Motion
// frame (a root position and one rotation per joint; what files hold). core/configuration.h converts between
// them. From q, every joint's transform comes from ParentFromJoint, and the lengths may come from a
// ModelParameters<T> so that a solver differentiates with respect to them as well as to q.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/kinematic_model.h"
#include "core/model_parameters.h"
#include "core/motion.h"
#include "core/rigid3.h"

namespace mocap {

namespace internal {
// The chain walk shared by both ForwardKinematics forms; offset(j) gives joint j's offset_in_parent.
template <typename T, typename OffsetOfJoint>
void WalkChain(const KinematicModel& model, const T* q, const OffsetOfJoint& offset,
               Rigid3<T>* world_from_segment) {
  for (int j = 0; j < model.NumJoints(); ++j) {
    const Joint& joint = model.joint(j);
    const Rigid3<T> parent_from_joint =
        ParentFromJoint<T>(joint, offset(j), q + model.ConfigurationOffset(j));
    world_from_segment[j] = j == 0 ? parent_from_joint : world_from_segment[joint.parent] * parent_from_joint;
  }
}
}  // namespace internal

// world_from_segment[j] for every joint j from the configuration q (model.nq() numbers), with the segment
// offsets of parameters (which must fit the model). world_from_segment must hold NumJoints() entries.
template <typename T>
void ForwardKinematics(const KinematicModel& model, const ModelParameters<T>& parameters, const T* q,
                       Rigid3<T>* world_from_segment) {
  internal::WalkChain(
      model, q, [&](int j) -> const Eigen::Matrix<T, 3, 1>& { return parameters.offset_in_parent[j]; },
      world_from_segment);
}

// The same with the model's own segment offsets.
template <typename T>
void ForwardKinematics(const KinematicModel& model, const T* q, Rigid3<T>* world_from_segment) {
  internal::WalkChain(
      model, q,
      [&](int j) -> Eigen::Matrix<T, 3, 1> { return model.joint(j).offset_in_parent.template cast<T>(); },
      world_from_segment);
}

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

// The same with the marker offset of parameters.
template <typename T>
Eigen::Matrix<T, 3, 1> MarkerPositionInWorld(const KinematicModel& model,
                                             const ModelParameters<T>& parameters, int marker,
                                             const Rigid3<T>* world_from_segment) {
  return world_from_segment[model.marker(marker).segment] * parameters.offset_in_segment[marker];
}

// Convenience form over a configuration (size checked: std::invalid_argument).
std::vector<Rigid3d> SegmentPosesInWorld(const KinematicModel& model, const Eigen::VectorXd& q);
// Convenience forms over a Motion frame (the motion's joints must be the model's, in order: checked).
std::vector<Rigid3d> SegmentPosesInWorld(const KinematicModel& model, const Motion& motion, int frame);
std::vector<Eigen::Vector3d> JointPositionsInWorld(const KinematicModel& model, const Motion& motion,
                                                   int frame);
std::vector<Eigen::Vector3d> MarkerPositionsInWorld(const KinematicModel& model,
                                                    const std::vector<Rigid3d>& world_from_segment);
// Throws std::invalid_argument unless motion.JointNames() equals model.JointNames().
void CheckMotionMatchesModel(const KinematicModel& model, const Motion& motion);

}  // namespace mocap
