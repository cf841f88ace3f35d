// tests/testing/model_builders.h — small builders for kinematic models written in tests.
#pragma once

#include <string>

#include "core/kinematic_model.h"

namespace mocap::testing {

// A joint with a name, a parent, a type and an offset; axes, limits and capsule empty.
inline Joint MakeJoint(const std::string& name, int parent, JointType type,
                       const Eigen::Vector3d& offset_in_parent = {0, 0, 0}) {
  Joint joint;
  joint.name = name;
  joint.parent = parent;
  joint.type = type;
  joint.offset_in_parent = offset_in_parent;
  return joint;
}

}  // namespace mocap::testing
