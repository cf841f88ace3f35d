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
//   kCoordinate its coordinates (radians or metres as each one's kind), in order   N   N
// Quaternions in q are stored x, y, z, w: Eigen's memory order (Eigen::Map<Eigen::Quaternion<T>> reads them
// in place) and Pinocchio's. A Ceres solver must give a ball block ceres::EigenQuaternionManifold and a free
// block ceres::ProductManifold<ceres::EuclideanManifold<3>, ceres::EigenQuaternionManifold>;
// ceres::QuaternionManifold and ceres/rotation.h expect w, x, y, z and would silently read another rotation.
// Angles are radians; the tangent and the Lie-group operations on q are in core/configuration.h.
//
// Axes are unit vectors in the joint frame. Limits are per angle in radians: hinge and universal per axis;
// ball limits, when present, bound the three components of the rotation vector (axis * angle) in the joint
// frame.
//
// A coordinate-driven joint (kCoordinate, OpenSim's CustomJoint) has N named coordinates (Coordinate: kind,
// range, default value, clamped, locked; angles in radians, translations in metres, never wrapped) and a
// spatial transform of six TransformAxis: three rotations, then three translations, each an amount
// f_k(q) (core/coordinate_function.h: a constant or a function of one coordinate) about or along a unit axis.
// With OpenSim's semantics (Simbody's FunctionBased mobilizer), between the joint's parent frame P and its
// child frame C:
//   P_from_C(q) = Rigid3(R(a0, f0) * R(a1, f1) * R(a2, f2),  f3 a3 + f4 a4 + f5 a5)
// the rotations body-fixed (each about its axis in the frame the previous ones rotated to), the translation
// in P. P is fixed in the parent segment by rest_rotation and offset_in_parent (OpenSim's parent offset
// frame), C in the joint's own segment by segment_from_child_frame (the child offset frame: the segment is
// the child body, whose frame need not be C), so
//   parent_from_joint = Rigid3(rest_rotation, offset_in_parent) * P_from_C(q) * segment_from_child_frame^-1
// and its local rotation R (parent_from_joint's rotation is rest_rotation * R) is
// R(a0, f0) R(a1, f1) R(a2, f2) * segment_from_child_frame.rotation^-1. Its nq and nv depend on the joint,
// not only on its type: use ConfigurationSize(const Joint&). A coordinate root is a base moved by its
// coordinates (offset_in_parent places P in the world). A Motion frame (root position and local rotations)
// holds such a joint's rotation but not its q-dependent translation, except at the root. (OpenSim's own
// static pose of its subject01 model puts our import's markers within 1 um of OpenSim's:
// tests/core/io/osim_test.cc.)
//
// Coordinate tasks (OpenSim's IKCoordinateTask: hold a coordinate near a value, with a weight) belong to the
// model too (coordinate_tasks(), WithCoordinateTasks), so that an importer carries them to the solver.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/coordinate_function.h"
#include "core/rigid3.h"

namespace mocap {

enum class JointType { kFree, kBall, kHinge, kUniversal, kFixed, kCoordinate };

// "free", "ball", "hinge", "universal", "fixed", "coordinate".
const char* JointTypeName(JointType type);
std::optional<JointType> JointTypeFromName(const std::string& name);
// nq and nv of one joint of a type (the table above); constexpr so that fixed-size solver blocks can name
// them. A coordinate joint's size is its number of coordinates, which the type does not say: asking the type
// throws std::invalid_argument (use the Joint overloads below).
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
    case JointType::kCoordinate:
      throw std::invalid_argument("a coordinate joint's size depends on the joint: ConfigurationSize(joint)");
  }
  return 0;
}
constexpr int TangentSize(JointType type) {
  return type == JointType::kFree ? 6 : type == JointType::kBall ? 3 : ConfigurationSize(type);
}

// One coordinate of a coordinate joint (OpenSim's Coordinate).
enum class CoordinateKind { kRotational, kTranslational };  // Radians or metres.
struct Coordinate {
  std::string name;  // Unique across the model's coordinate joints.
  CoordinateKind kind = CoordinateKind::kRotational;
  double default_value = 0;                    // Radians or metres; a locked coordinate stays at it.
  std::pair<double, double> range{-1e9, 1e9};  // (lower, upper), radians or metres.
  bool clamped = false;                        // Whether solvers must keep the coordinate within range.
  bool locked = false;                         // Whether solvers must keep the coordinate at default_value.
};

// One of the six axes of a coordinate joint's spatial transform: f(q) radians about axis (the first three)
// or metres along it (the last three).
struct TransformAxis {
  Eigen::Vector3d axis{1, 0, 0};  // Unit.
  CoordinateFunction function;
};

// An IK task on one coordinate (OpenSim's IKCoordinateTask): weight * (q_c - target)^2 in the objective.
struct CoordinateTask {
  std::string coordinate;  // A coordinate of the model.
  double weight = 1;
  // The target: the coordinate's default_value, `value` (radians or metres), or a coordinates file's value
  // at the frame (OpenSim's from_file; the solver is given the file).
  enum class Target { kDefaultValue, kManualValue, kFromFile };
  Target target = Target::kDefaultValue;
  double value = 0;
};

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
  // The joint's local rotation in the marker set's static posture: how the protocol asks the subject to stand
  // for the static trial (arms a little away from the body, say). Subject calibration's posture prior centres
  // on it (ik/subject_calibration.h); the identity (the rest pose) by default.
  Eigen::Quaterniond static_rotation = Eigen::Quaterniond::Identity();
  std::vector<Eigen::Vector3d> axes;                  // Hinge: 1, universal: 2; unit, in the joint frame.
  std::vector<std::pair<double, double>> limits_rad;  // Empty, or one (lower, upper) per angle (see above).
  std::optional<Capsule> capsule;                     // Body shape of the segment, when known.
  // kCoordinate only (see above); empty, and the identity, for the other types.
  std::vector<Coordinate> coordinates;
  std::vector<TransformAxis> transform;  // Six: rotation1..3, translation1..3.
  Rigid3d segment_from_child_frame;
};

// nq and nv of one joint, of any type.
int ConfigurationSize(const Joint& joint);
int TangentSize(const Joint& joint);

// A marker fixed on a segment.
struct Marker {
  std::string name;
  int segment = 0;                             // Joint index whose frame carries the marker.
  Eigen::Vector3d offset_in_segment{0, 0, 0};  // Metres.
  double weight = 1;                           // Relative weight in fitting.
  double diameter_m = 0.014;
  // How far (SD per axis of the segment frame, metres) a subject's marker may sit from offset_in_segment
  // after scaling: small for an anatomical marker on a palpated landmark, large along the directions a
  // technical marker (a thigh wand) is free to take. Zero: the calibration's default
  // (ik/subject_calibration.h marker_offset_prior_sd_m).
  Eigen::Vector3d placement_sd_m{0, 0, 0};
};

class KinematicModel {
 public:
  KinematicModel() = default;
  // Validates: at least one joint, joint 0 the only root, parents listed before children, unique non-empty
  // names, axes and limits sized for each type and axes unit length, markers on existing segments with unique
  // names, finite numbers. A coordinate joint: six unit transform axes whose functions use only its own
  // coordinates, coordinate names unique across the model, finite defaults and ranges with lower <= upper
  // (a default outside the range is allowed, as OpenSim allows it), a unit child-frame rotation; no axes or
  // limits_rad (ranges are per coordinate). Other types: no coordinates or transform. Throws
  // std::invalid_argument naming the joint or marker.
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

  // Coordinates of coordinate joints by name: the joint and the index within its coordinates, and the index
  // in q (ConfigurationOffset(joint) + index). std::nullopt when no coordinate has the name.
  struct CoordinateRef {
    int joint = 0;
    int index = 0;
    int q_index = 0;
  };
  std::optional<CoordinateRef> FindCoordinate(const std::string& name) const;
  std::vector<std::string> CoordinateNames() const;  // In q order.

  const std::vector<CoordinateTask>& coordinate_tasks() const { return coordinate_tasks_; }
  // A copy with these tasks; throws std::invalid_argument naming a task whose coordinate does not exist or
  // whose weight is negative or not finite.
  KinematicModel WithCoordinateTasks(std::vector<CoordinateTask> tasks) const;

 private:
  std::string name_;
  std::vector<Joint> joints_;
  std::vector<Marker> markers_;
  std::vector<CoordinateTask> coordinate_tasks_;
  std::vector<std::vector<int>> children_;
  std::vector<int> q_offsets_, v_offsets_;
  int nq_ = 0, nv_ = 0;
};

// The rotation and translation P_from_C(q) of a coordinate joint's spatial transform (see above).
template <typename T>
Rigid3<T> CoordinateJointTransform(const Joint& joint, const T* q) {
  Eigen::Quaternion<T> rotation = Eigen::Quaternion<T>::Identity();
  Eigen::Matrix<T, 3, 1> translation = Eigen::Matrix<T, 3, 1>::Zero();
  for (int k = 0; k < 3; ++k) {
    rotation = rotation *
               QuaternionFromAxisAngle<T>(joint.transform[k].axis.cast<T>(), joint.transform[k].function(q));
  }
  for (int k = 3; k < 6; ++k)
    translation += joint.transform[k].axis.cast<T>() * joint.transform[k].function(q);
  return Rigid3<T>(rotation, translation);
}

// The local rotation R of a joint from its configuration block (ConfigurationSize(joint) numbers, see
// above): a free joint's or a ball's quaternion (x, y, z, w), hinge and universal angles in radians, a
// coordinate joint's spatial rotation times its child frame's inverse rotation; fixed gives the identity.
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
    case JointType::kCoordinate:
      return CoordinateJointTransform(joint, q).rotation *
             joint.segment_from_child_frame.rotation.conjugate().template cast<T>();
    case JointType::kFixed:
      break;
  }
  return Eigen::Quaternion<T>::Identity();
}

// parent_from_joint of one joint from its configuration block q, with offset_in_parent given separately so
// that a solver can differentiate with respect to it (subject calibration; pass joint.offset_in_parent
// otherwise):
//   free:       Rigid3(rest_rotation * R, q[0..2])           (offset_in_parent not used, see above)
//   coordinate: Rigid3(rest_rotation, offset_in_parent) * P_from_C(q) * segment_from_child_frame^-1
//   others:     Rigid3(rest_rotation * R, offset_in_parent)
// Forward kinematics calls nothing else per joint.
template <typename T>
Rigid3<T> ParentFromJoint(const Joint& joint, const Eigen::Matrix<T, 3, 1>& offset_in_parent, const T* q) {
  if (joint.type == JointType::kCoordinate) {
    return Rigid3<T>(joint.rest_rotation.cast<T>(), offset_in_parent) * CoordinateJointTransform(joint, q) *
           joint.segment_from_child_frame.Inverse().template Cast<T>();
  }
  const Eigen::Quaternion<T> rotation =
      joint.rest_rotation.cast<T>() * LocalRotationFromConfiguration(joint, q);
  if (joint.type == JointType::kFree) return Rigid3<T>(rotation, Eigen::Matrix<T, 3, 1>(q[0], q[1], q[2]));
  return Rigid3<T>(rotation, offset_in_parent);
}

}  // namespace mocap
