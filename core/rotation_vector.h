// core/rotation_vector.h — the exponential and logarithm of SO(3) on unit quaternions.
//
// A rotation vector is axis * angle (radians, right-hand rule): exp maps it to the unit quaternion
// (cos(angle/2), sin(angle/2) * axis), log maps a unit quaternion back to the rotation vector whose angle
// lies in [0, pi] (q and -q are the same rotation: log returns the shorter way round for both).
//
// Templated on the scalar so the same code serves double and ceres::Jet. Both are safe to differentiate at
// the identity: below an angle of 1e-5 rad they switch to Taylor series in |v|^2, so no square root of zero
// is differentiated; the series are truncated after the angle^2 term, whose successor is below 1e-20 there.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace mocap {

namespace internal {
// Squared angle (or squared vector part) below which the Taylor branches apply: 1e-5 rad.
inline constexpr double kRotationVectorSeriesThreshold2 = 1e-10;
}  // namespace internal

// exp: the unit quaternion of rotation_vector (radians).
template <typename T>
Eigen::Quaternion<T> QuaternionFromRotationVector(const Eigen::Matrix<T, 3, 1>& rotation_vector) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T angle2 = rotation_vector.squaredNorm();
  T w, scale;  // q = (w, scale * rotation_vector).
  if (angle2 < T(internal::kRotationVectorSeriesThreshold2)) {
    w = T(1) - angle2 / T(8);
    scale = T(0.5) - angle2 / T(48);
  } else {
    const T angle = sqrt(angle2);
    w = cos(angle / T(2));
    scale = sin(angle / T(2)) / angle;
  }
  return Eigen::Quaternion<T>(w, scale * rotation_vector.x(), scale * rotation_vector.y(),
                              scale * rotation_vector.z());
}

// log: the rotation vector of the unit quaternion q, angle in [0, pi].
template <typename T>
Eigen::Matrix<T, 3, 1> RotationVectorFromQuaternion(const Eigen::Quaternion<T>& q) {
  using std::atan2;
  using std::sqrt;
  // Work on the representative with w >= 0: the rotation of angle <= pi.
  const bool flip = q.w() < T(0);
  const T w = flip ? -q.w() : q.w();
  const Eigen::Matrix<T, 3, 1> u = flip ? Eigen::Matrix<T, 3, 1>(-q.vec()) : Eigen::Matrix<T, 3, 1>(q.vec());
  const T n2 = u.squaredNorm();
  T scale;  // rotation_vector = scale * u.
  if (n2 < T(internal::kRotationVectorSeriesThreshold2)) {
    // 2 atan(n / w) / n = (2 / w) (1 - n^2 / (3 w^2) + ...); w is close to 1 here.
    scale = (T(2) / w) * (T(1) - n2 / (T(3) * w * w));
  } else {
    const T n = sqrt(n2);
    scale = T(2) * atan2(n, w) / n;
  }
  return scale * u;
}

// The cross-product matrix [v]x, for which [v]x u = v x u.
template <typename T>
Eigen::Matrix<T, 3, 3> CrossMatrix(const Eigen::Matrix<T, 3, 1>& v) {
  Eigen::Matrix<T, 3, 3> m;
  m << T(0), -v.z(), v.y(), v.z(), T(0), -v.x(), -v.y(), v.x(), T(0);
  return m;
}

}  // namespace mocap
