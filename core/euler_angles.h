// core/euler_angles.h — joint rotations as three angles about the joint frame's axes, in a stated order, as
// biomechanics reports them (flexion, abduction, rotation: the Cardan sequence of Grood and Suntay and of the
// ISB recommendations).
//
// An order is three distinct axes of the joint's frame, "xzy" say: the rotation is
//   R = R_x(angle1) * R_z(angle2) * R_y(angle3)
// (intrinsic: each angle about the axis as the previous rotations left it; equal to extrinsic rotations in
// the reverse order). Angles are radians, right-hand rule about the positive axis. In the full-body model's
// joint frames (x the subject's left, y up, z forward) "xzy" is flexion-extension about the medio-lateral
// axis, then ab-adduction about the antero-posterior axis, then axial rotation about the long axis; signs
// follow the axes, not a side's clinical convention (a left hip's flexion is a negative angle about +x).
//
// angle2 lies in [-pi/2, pi/2], angle1 and angle3 in (-pi, pi]. At angle2 = +-pi/2 (gimbal lock) only
// angle1 -+ angle3 is defined: angle3 is set to 0 and angle1 carries the rotation.
#pragma once

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mocap {

// Axis indices (0 = x, 1 = y, 2 = z) of an order.
using EulerOrder = std::array<int, 3>;

// Parses "xzy" (any case): three distinct letters of x, y, z. std::nullopt otherwise.
std::optional<EulerOrder> ParseEulerOrder(const std::string& text);
std::string EulerOrderName(const EulerOrder& order);

// The angles (radians) of a unit quaternion in an order.
Eigen::Vector3d EulerAnglesFromQuaternion(const Eigen::Quaterniond& rotation, const EulerOrder& order);
// The rotation of three angles (radians) in an order.
Eigen::Quaterniond QuaternionFromEulerAngles(const Eigen::Vector3d& angles, const EulerOrder& order);

}  // namespace mocap
