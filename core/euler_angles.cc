// core/euler_angles.cc — Cardan angles of a rotation matrix (see the header).
#include "core/euler_angles.h"

#include <algorithm>
#include <cctype>
#include <cmath>

namespace mocap {

std::optional<EulerOrder> ParseEulerOrder(const std::string& text) {
  if (text.size() != 3) return std::nullopt;
  EulerOrder order{};
  for (int k = 0; k < 3; ++k) {
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(text[k])));
    if (c < 'x' || c > 'z') return std::nullopt;
    order[k] = c - 'x';
  }
  if (order[0] == order[1] || order[1] == order[2] || order[0] == order[2]) return std::nullopt;
  return order;
}

std::string EulerOrderName(const EulerOrder& order) {
  std::string name;
  for (const int axis : order) name += static_cast<char>('x' + axis);
  return name;
}

Eigen::Vector3d EulerAnglesFromQuaternion(const Eigen::Quaterniond& rotation, const EulerOrder& order) {
  const Eigen::Matrix3d r = rotation.normalized().toRotationMatrix();
  const int i = order[0], j = order[1], k = order[2];
  // +1 for the cyclic orders (xyz, yzx, zxy), -1 for the others.
  const double s = (j - i + 3) % 3 == 1 ? 1.0 : -1.0;
  // R = R_i(a) R_j(b) R_k(c): R(i, k) = s sin b; R(j, k) = -s sin a cos b, R(k, k) = cos a cos b;
  // R(i, j) = -s cos b sin c, R(i, i) = cos b cos c.
  const double sin_b = std::clamp(s * r(i, k), -1.0, 1.0);
  const double b = std::asin(sin_b);
  if (std::abs(sin_b) > 1 - 1e-12) {
    // Gimbal lock: R_i(a) R_j(+-pi/2) with c = 0; R(k, j) = s sin a ... read a from the block that remains.
    const double a = std::atan2(s * r(k, j), r(j, j));
    return {a, b, 0};
  }
  return {std::atan2(-s * r(j, k), r(k, k)), b, std::atan2(-s * r(i, j), r(i, i))};
}

Eigen::Quaterniond QuaternionFromEulerAngles(const Eigen::Vector3d& angles, const EulerOrder& order) {
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (int n = 0; n < 3; ++n)
    q = q * Eigen::Quaterniond(Eigen::AngleAxisd(angles[n], Eigen::Vector3d::Unit(order[n])));
  return q;
}

}  // namespace mocap
