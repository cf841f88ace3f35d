// core/configuration.h — the configuration space of a kinematic model: configurations q (size nq), tangent
// vectors v (size nv), and the Lie-group operations that solvers step with (Pinocchio's Neutral, Normalize,
// Integrate, Difference), plus the conversions between q and a Motion frame.
//
// The layout of q per joint type, and the quaternion order x, y, z, w, are in core/kinematic_model.h. The
// tangent per joint type:
//   kFree       [linear (3, metres, in the world), angular (3, radians, in the root's frame)]
//   kBall       angular (3, radians, in the joint's frame)
//   kHinge      the angle's increment (1)
//   kUniversal  the two angles' increments (2)
//   kFixed      none
//   kCoordinate the coordinates' increments (N)
// Integrate(q, v) = q ⊕ v per joint, with exp from core/rotation_vector.h:
//   free       position + linear, quaternion * exp(angular): R^3 x SO(3), not SE(3), so the position moves
//              in the world whatever the root's rotation
//   ball       quaternion * exp(angular): a right (local) perturbation, as Pinocchio's SO(3)
//   hinge, universal, coordinate  coordinates + increments: coordinates in R, never wrapped
// Difference(q0, q1) = q1 ⊖ q0 is its inverse: Integrate(q0, Difference(q0, q1)) is q1 (as rotations: a
// quaternion and its negative are the same rotation), and Difference(q0, Integrate(q0, v)) is v while every
// rotation in v is shorter than pi (Difference takes the shorter way round).
//
// A coordinate joint's size is its own (its number of coordinates), so the per-joint forms over a JointType
// throw std::invalid_argument for it; the forms over a Joint serve every type.
//
// In Ceres: the manifolds named in kinematic_model.h parametrise the same set of configurations but with
// their own tangent: ceres::EigenQuaternionManifold's Plus(x, d) is exp(2 d) * x (a left, parent-frame
// perturbation by twice d), so Minus(y, x) = 0.5 * R(x) * Difference(x, y) for a ball. Either converges to
// the same solution; a solver that wants this file's tangent (priors, covariances in joint frames) wraps
// Integrate and Difference in its own ceres::Manifold.
//
// The per-joint forms are templated on the scalar (double, ceres::Jet) and read and write raw blocks, so that
// they serve inside cost functions and manifolds; the whole-model forms over Eigen::VectorXd check sizes and
// throw std::invalid_argument.
#pragma once

#include <stdexcept>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/kinematic_model.h"
#include "core/motion.h"
#include "core/rotation_vector.h"

namespace mocap {

// q_plus_v = q ⊕ v for one joint of the given type (blocks of ConfigurationSize and TangentSize numbers).
// q_plus_v may be q.
template <typename T>
void IntegrateJoint(JointType type, const T* q, const T* v, T* q_plus_v) {
  using Quaternion = Eigen::Quaternion<T>;
  using Vector3 = Eigen::Matrix<T, 3, 1>;
  switch (type) {
    case JointType::kFree: {
      const Quaternion rotation = Eigen::Map<const Quaternion>(q + 3) *
                                  QuaternionFromRotationVector<T>(Eigen::Map<const Vector3>(v + 3));
      for (int i = 0; i < 3; ++i) q_plus_v[i] = q[i] + v[i];
      Eigen::Map<Quaternion>{q_plus_v + 3} = rotation;
      return;
    }
    case JointType::kBall: {
      const Quaternion rotation =
          Eigen::Map<const Quaternion>(q) * QuaternionFromRotationVector<T>(Eigen::Map<const Vector3>(v));
      Eigen::Map<Quaternion>{q_plus_v} = rotation;
      return;
    }
    case JointType::kUniversal:
      q_plus_v[1] = q[1] + v[1];
      [[fallthrough]];
    case JointType::kHinge:
      q_plus_v[0] = q[0] + v[0];
      return;
    case JointType::kFixed:
      return;
    case JointType::kCoordinate:
      throw std::invalid_argument("IntegrateJoint: a coordinate joint needs the Joint, not its type");
  }
}

// v = q1 ⊖ q0 for one joint of the given type.
template <typename T>
void DifferenceJoint(JointType type, const T* q0, const T* q1, T* v) {
  using Quaternion = Eigen::Quaternion<T>;
  using Vector3 = Eigen::Matrix<T, 3, 1>;
  switch (type) {
    case JointType::kFree:
      for (int i = 0; i < 3; ++i) v[i] = q1[i] - q0[i];
      Eigen::Map<Vector3>{v + 3} = RotationVectorFromQuaternion<T>(
          Eigen::Map<const Quaternion>(q0 + 3).conjugate() * Eigen::Map<const Quaternion>(q1 + 3));
      return;
    case JointType::kBall:
      Eigen::Map<Vector3>{v} = RotationVectorFromQuaternion<T>(Eigen::Map<const Quaternion>(q0).conjugate() *
                                                               Eigen::Map<const Quaternion>(q1));
      return;
    case JointType::kUniversal:
      v[1] = q1[1] - q0[1];
      [[fallthrough]];
    case JointType::kHinge:
      v[0] = q1[0] - q0[0];
      return;
    case JointType::kFixed:
      return;
    case JointType::kCoordinate:
      throw std::invalid_argument("DifferenceJoint: a coordinate joint needs the Joint, not its type");
  }
}

// The same for a joint of any type (a coordinate joint's blocks hold ConfigurationSize(joint) numbers).
template <typename T>
void IntegrateJoint(const Joint& joint, const T* q, const T* v, T* q_plus_v) {
  if (joint.type != JointType::kCoordinate) return IntegrateJoint(joint.type, q, v, q_plus_v);
  for (std::size_t i = 0; i < joint.coordinates.size(); ++i) q_plus_v[i] = q[i] + v[i];
}

template <typename T>
void DifferenceJoint(const Joint& joint, const T* q0, const T* q1, T* v) {
  if (joint.type != JointType::kCoordinate) return DifferenceJoint(joint.type, q0, q1, v);
  for (std::size_t i = 0; i < joint.coordinates.size(); ++i) v[i] = q1[i] - q0[i];
}

// The whole model's q ⊕ v and q1 ⊖ q0 on raw arrays (nq and nv numbers); q_plus_v may be q.
template <typename T>
void Integrate(const KinematicModel& model, const T* q, const T* v, T* q_plus_v) {
  for (int j = 0; j < model.NumJoints(); ++j) {
    const int iq = model.ConfigurationOffset(j);
    IntegrateJoint(model.joint(j), q + iq, v + model.TangentOffset(j), q_plus_v + iq);
  }
}

template <typename T>
void Difference(const KinematicModel& model, const T* q0, const T* q1, T* v) {
  for (int j = 0; j < model.NumJoints(); ++j) {
    const int iq = model.ConfigurationOffset(j);
    DifferenceJoint(model.joint(j), q0 + iq, q1 + iq, v + model.TangentOffset(j));
  }
}

// Checked forms (sizes nq and nv).
Eigen::VectorXd Integrate(const KinematicModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& v);
Eigen::VectorXd Difference(const KinematicModel& model, const Eigen::VectorXd& q0, const Eigen::VectorXd& q1);

// The rest pose: a free root at the world origin, every quaternion the identity (0, 0, 0, 1), every angle 0,
// and every coordinate of a coordinate joint at its default value. Without coordinate joints it is the pose
// of a Motion frame at rest (Motion's constructor), so both give the same forward kinematics.
Eigen::VectorXd Neutral(const KinematicModel& model);

// Divides every quaternion of q by its norm (solvers and files drift off the unit sphere); other entries are
// left as they are. Throws std::invalid_argument when a quaternion is zero or not finite, or q has the wrong
// size.
void Normalize(const KinematicModel& model, Eigen::VectorXd* q);

// Writes the pose q into frame `frame` of motion (whose joints must be the model's, in order: checked): every
// joint's local rotation (LocalRotationFromConfiguration, a fixed joint's the identity) and the root position
// (a free root's from q; a coordinate root's from its transform; a fixed-base root's is its
// offset_in_parent, see kinematic_model.h). Forward kinematics of the motion frame then equals forward
// kinematics of q, except for the q-dependent translations of non-root coordinate joints, which a Motion
// frame cannot hold (their segments sit at offset_in_parent).
void MotionFrameFromConfiguration(const KinematicModel& model, const Eigen::VectorXd& q, int frame,
                                  Motion* motion);

// The configuration closest to a Motion frame, and how far it is from it.
struct ConfigurationFromMotion {
  Eigen::VectorXd q;  // Size nq; quaternions normalised, angles in [-pi, pi] (std::remainder).
  // Per joint, the angle (radians, in [0, pi]) of the rotation from the projected local rotation to the
  // motion's: 0 for free and ball joints (they take any rotation); for a hinge or universal joint the part of
  // the rotation about other axes, which q cannot hold; for a fixed joint the whole rotation's angle. A model
  // with coordinate joints is not projected: std::invalid_argument naming the joint (the nearest coordinates
  // are an inverse-kinematics problem).
  std::vector<double> residual_angle_rad;
  // Distance (metres) of the motion's root position from a fixed-base root's offset_in_parent; 0 for a free
  // root.
  double root_position_residual_m = 0;

  double MaxResidualAngleRad() const;
};

// Projects frame `frame` of motion onto the model's configurations (the motion's joints must be the model's,
// in order: checked). A ball or free joint takes the rotation as it is (normalised). A hinge takes the twist
// of the rotation about its axis: angle 2 atan2(<u, a>, w) for the quaternion (w, u) and the axis a, the
// rotation about a nearest to it (largest |<q, q_hinge>|), so the residual is the swing. A universal joint
// takes the nearest product R0(a0, t0) R1(a1, t1): starting from both Tait-Bryan decompositions about a0, a1,
// a0 x a1 and improving each by alternating the closed-form nearest t0 (t1 fixed) and t1 (t0 fixed), keeping
// the nearer; exact when the rotation is such a product, a local best fit otherwise.
ConfigurationFromMotion ConfigurationFromMotionFrame(const KinematicModel& model, const Motion& motion,
                                                     int frame);

}  // namespace mocap
