// core/rigid3.h — rigid transforms in the target_from_source convention.
//
// A Rigid3<T> named b_from_a maps points of frame a into frame b: x_in_b = rotation * x_in_a + translation.
// Composition reads right to left: c_from_a = c_from_b * b_from_a. Rotations are unit Hamilton quaternions
// (Eigen::Quaternion, stored x,y,z,w). Templated on the scalar so the same code serves double and ceres::Jet.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mocap {

template <typename T>
struct Rigid3 {
  using Vector3 = Eigen::Matrix<T, 3, 1>;
  using Quaternion = Eigen::Quaternion<T>;

  Quaternion rotation = Quaternion::Identity();
  Vector3 translation = Vector3::Zero();

  Rigid3() = default;
  Rigid3(const Quaternion& r, const Vector3& t) : rotation(r), translation(t) {}

  static Rigid3 Identity() { return Rigid3(); }
  static Rigid3 FromMatrix(const Eigen::Matrix<T, 3, 3>& r, const Vector3& t) {
    return Rigid3(Quaternion(r), t);
  }

  // x_in_b = rotation * x_in_a + translation.
  Vector3 operator*(const Vector3& point) const { return rotation * point + translation; }
  // (this * other)(x) = this(other(x)).
  Rigid3 operator*(const Rigid3& other) const {
    return Rigid3(rotation * other.rotation, rotation * other.translation + translation);
  }
  Rigid3 Inverse() const {
    const Quaternion inverse_rotation = rotation.conjugate();
    return Rigid3(inverse_rotation, -(inverse_rotation * translation));
  }
  Eigen::Matrix<T, 3, 3> RotationMatrix() const { return rotation.toRotationMatrix(); }
  // The 3x4 matrix [R | t].
  Eigen::Matrix<T, 3, 4> Matrix3x4() const {
    Eigen::Matrix<T, 3, 4> m;
    m.template leftCols<3>() = RotationMatrix();
    m.col(3) = translation;
    return m;
  }
  template <typename U>
  Rigid3<U> Cast() const {
    return Rigid3<U>(rotation.template cast<U>(), translation.template cast<U>());
  }
};

using Rigid3d = Rigid3<double>;

// Rotation about a unit axis by angle_rad (right-hand rule).
template <typename T>
Eigen::Quaternion<T> QuaternionFromAxisAngle(const Eigen::Matrix<T, 3, 1>& unit_axis, const T& angle_rad) {
  using std::cos;
  using std::sin;
  const T half = angle_rad * T(0.5);
  const T s = sin(half);
  return Eigen::Quaternion<T>(cos(half), unit_axis.x() * s, unit_axis.y() * s, unit_axis.z() * s);
}

// Quaternion order at the boundaries: Eigen stores (x, y, z, w); ceres/rotation.h and files use (w, x, y, z).
inline Eigen::Vector4d ToWxyz(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
inline Eigen::Quaterniond FromWxyz(const Eigen::Vector4d& wxyz) {
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
}

}  // namespace mocap
