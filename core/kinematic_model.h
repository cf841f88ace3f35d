// core/kinematic_model.h — the kinematic chain and its marker set (a "model"), immutable after construction.
//
// Joints form a tree listed parents-first (joint 0 is the root). Each joint's frame is also its segment's
// frame: the segment that the joint moves. At the rest pose (every local rotation the identity) a joint's
// frame is its parent's frame rotated by rest_rotation and moved to offset_in_parent:
//   parent_from_joint = Rigid3(rest_rotation * R, offset_in_parent),
// where R is the joint's local rotation (child relative to parent, in the model's rest frame).
// ParentFromJoint below is the one place that turns a joint's configuration into this transform.
//
// The root: world_from_root = Rigid3(rest_rotation * R, root position). From a configuration, a free root's
// position is in q and its offset_in_parent is not used; a root of another type is a fixed base whose
// position is its offset_in_parent. From a Motion frame, the position is the motion's root position, whatever
// the type.
//
// Configuration q (size nq) and tangent v (size nv) per joint, kept apart as Pinocchio keeps them; a model's
// q and v are the joints' blocks in joint order (KinematicModel::ConfigurationOffset, TangentOffset):
//   type        q                                                              nq  nv
//   kFree       position (3, metres, world), unit quaternion x, y, z, w (4)    7   6   (root only)
//   kBall       unit quaternion x, y, z, w                                     4   3
//   kHinge      angle about axes[0]                                            1   1
//   kUniversal  angle about axes[0], then about axes[1] (R = R0 * R1)          2   2
//   kFixed      none                                                           0   0
// Quaternions in q are stored x, y, z, w: Eigen's memory order (Eigen::Map<Eigen::Quaternion<T>> reads them
// in place) and Pinocchio's. A Ceres solver must give a ball block ceres::EigenQuaternionManifold and a free
// block ceres::ProductManifold<ceres::EuclideanManifold<3>, ceres::EigenQuaternionManifold>;
// ceres::QuaternionManifold and ceres/rotation.h expect w, x, y, z and would silently read another rotation.
// Angles are radians; the tangent and the Lie-group operations on q are in core/configuration.h.
//
// Axes are unit vectors in the joint frame. Limits are per angle in radians: hinge and universal per axis;
// ball limits, when present, bound the three components of the rotation vector (axis * angle) in the joint
// frame.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/rigid3.h"

namespace mocap {

enum class JointType { kFree, kBall, kHinge, kUniversal, kFixed };

const char* JointTypeName(JointType type);  // "free", "ball", "hinge", "universal", "fixed".
std::optional<JointType> JointTypeFromName(const std::string& name);
// nq and nv of one joint (the table above); constexpr so that fixed-size solver blocks can name them.
constexpr int ConfigurationSize(JointType type) {
  switch (type) {
    case JointType::kFree:
      return 7;
    case JointType::kBall:
      return 4;
    case JointType::kHinge:
      return 1;
    case JointType::kUniversal:
      return 2;
    case JointType::kFixed:
      break;
  }
  return 0;
}
constexpr int TangentSize(JointType type) {
  return type == JointType::kFree ? 6 : type == JointType::kBall ? 3 : ConfigurationSize(type);
}

// A capsule (segment body shape, for occlusion): the points within radius_m of the segment [from, to].
struct Capsule {
  Eigen::Vector3d from_in_segment{0, 0, 0};
  Eigen::Vector3d to_in_segment{0, 0, 0};
  double radius_m = 0;
};

struct Joint {
  std::string name;
  int parent = -1;  // Index of the parent joint; -1 for the root.
  JointType type = JointType::kBall;
  // Metres, in the parent's frame. A root's: unused when free; a fixed base's position in the world
  // otherwise.
  Eigen::Vector3d offset_in_parent{0, 0, 0};
  Eigen::Quaterniond rest_rotation = Eigen::Quaterniond::Identity();  // parent_from_joint rotation at rest.
  std::vector<Eigen::Vector3d> axes;                  // Hinge: 1, universal: 2; unit, in the joint frame.
  std::vector<std::pair<double, double>> limits_rad;  // Empty, or one (lower, upper) per angle (see above).
  std::optional<Capsule> capsule;                     // Body shape of the segment, when known.
};

// A marker fixed on a segment.
struct Marker {
  std::string name;
  int segment = 0;                             // Joint index whose frame carries the marker.
  Eigen::Vector3d offset_in_segment{0, 0, 0};  // Metres.
  double weight = 1;                           // Relative weight in fitting.
  double diameter_m = 0.014;
};

class KinematicModel {
 public:
  KinematicModel() = default;
  // Validates: at least one joint, joint 0 the only root, parents listed before children, unique non-empty
  // names, axes and limits sized for each type and axes unit length, markers on existing segments with unique
  // names, finite numbers. Throws std::invalid_argument naming the joint or marker.
  KinematicModel(std::string name, std::vector<Joint> joints, std::vector<Marker> markers = {});

  const std::string& Name() const { return name_; }
  int NumJoints() const { return static_cast<int>(joints_.size()); }
  int NumMarkers() const { return static_cast<int>(markers_.size()); }
  const Joint& joint(int i) const { return joints_.at(i); }
  const std::vector<Joint>& joints() const { return joints_; }
  const Marker& marker(int i) const { return markers_.at(i); }
  const std::vector<Marker>& markers() const { return markers_; }
  std::optional<int> JointIndex(const std::string& name) const;
  std::optional<int> MarkerIndex(const std::string& name) const;
  std::vector<std::string> JointNames() const;
  std::vector<std::string> MarkerNames() const;
  const std::vector<int>& Children(int joint) const { return children_.at(joint); }

  int nq() const { return nq_; }  // Sum of ConfigurationSize over joints.
  int nv() const { return nv_; }  // Sum of TangentSize over joints.
  int ConfigurationOffset(int joint) const { return q_offsets_.at(joint); }
  int TangentOffset(int joint) const { return v_offsets_.at(joint); }

  // A copy with another marker set (markers refer to this model's joints).
  KinematicModel WithMarkers(std::vector<Marker> markers) const;

 private:
  std::string name_;
  std::vector<Joint> joints_;
  std::vector<Marker> markers_;
  std::vector<std::vector<int>> children_;
  std::vector<int> q_offsets_, v_offsets_;
  int nq_ = 0, nv_ = 0;
};

// The local rotation R of a joint from its configuration block (ConfigurationSize(type) numbers, see above):
// a free joint's or a ball's quaternion (x, y, z, w), hinge and universal angles in radians; fixed gives the
// identity.
template <typename T>
Eigen::Quaternion<T> LocalRotationFromConfiguration(const Joint& joint, const T* q) {
  switch (joint.type) {
    case JointType::kFree:
      return Eigen::Quaternion<T>(q[6], q[3], q[4], q[5]);
    case JointType::kBall:
      return Eigen::Quaternion<T>(q[3], q[0], q[1], q[2]);
    case JointType::kHinge:
      return QuaternionFromAxisAngle<T>(joint.axes[0].cast<T>(), q[0]);
    case JointType::kUniversal:
      return QuaternionFromAxisAngle<T>(joint.axes[0].cast<T>(), q[0]) *
             QuaternionFromAxisAngle<T>(joint.axes[1].cast<T>(), q[1]);
    case JointType::kFixed:
      break;
  }
  return Eigen::Quaternion<T>::Identity();
}

// parent_from_joint of one joint from its configuration block q, with offset_in_parent given separately so
// that a solver can differentiate with respect to it (subject calibration; pass joint.offset_in_parent
// otherwise):
//   free:   Rigid3(rest_rotation * R, q[0..2])           (offset_in_parent not used, see above)
//   others: Rigid3(rest_rotation * R, offset_in_parent)
// Forward kinematics calls nothing else per joint: a new joint type (a coordinate-driven joint whose
// rotations and translations are functions of its coordinates) is one more case here and in
// core/configuration.h.
template <typename T>
Rigid3<T> ParentFromJoint(const Joint& joint, const Eigen::Matrix<T, 3, 1>& offset_in_parent, const T* q) {
  const Eigen::Quaternion<T> rotation =
      joint.rest_rotation.cast<T>() * LocalRotationFromConfiguration(joint, q);
  if (joint.type == JointType::kFree) return Rigid3<T>(rotation, Eigen::Matrix<T, 3, 1>(q[0], q[1], q[2]));
  return Rigid3<T>(rotation, offset_in_parent);
}

}  // namespace mocap
