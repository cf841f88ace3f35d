// core/model_parameters.h — the lengths of a model that subject calibration estimates, in the scalar a solver
// differentiates with.
//
// Forward kinematics (core/forward_kinematics.h) reads the segment offsets and marker offsets from here
// instead of the model's doubles, so a Ceres cost can make any of them parameter blocks: start from
// FromModel, then overwrite the entries being estimated with the block's Jets (or with a scale times the
// model's value). The joint types, axes, rest rotations and tree stay the model's.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/kinematic_model.h"

namespace mocap {

template <typename T>
struct ModelParameters {
  using Vector3 = Eigen::Matrix<T, 3, 1>;

  std::vector<Vector3> offset_in_parent;  // One per joint: Joint::offset_in_parent (metres, parent's frame).
  std::vector<Vector3>
      offset_in_segment;  // One per marker: Marker::offset_in_segment (metres, segment frame).

  // The model's own values, cast to T.
  static ModelParameters FromModel(const KinematicModel& model) {
    ModelParameters parameters;
    parameters.offset_in_parent.reserve(model.NumJoints());
    for (const Joint& joint : model.joints())
      parameters.offset_in_parent.push_back(joint.offset_in_parent.cast<T>());
    parameters.offset_in_segment.reserve(model.NumMarkers());
    for (const Marker& marker : model.markers()) {
      parameters.offset_in_segment.push_back(marker.offset_in_segment.cast<T>());
    }
    return parameters;
  }

  // True when the sizes match the model (one offset per joint, one per marker).
  bool Fits(const KinematicModel& model) const {
    return static_cast<int>(offset_in_parent.size()) == model.NumJoints() &&
           static_cast<int>(offset_in_segment.size()) == model.NumMarkers();
  }
};

// A copy of model with the offsets of parameters (which must fit it: std::invalid_argument otherwise, as for
// a non-finite offset): what subject calibration writes back once solved.
KinematicModel ModelWithParameters(const KinematicModel& model, const ModelParameters<double>& parameters);

}  // namespace mocap
