#include "core/euler_angles.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace mocap {
namespace {

constexpr double kTolerance = 1e-9;  // Radians: double precision through a rotation matrix and back.

std::vector<EulerOrder> AllOrders() {
  std::vector<EulerOrder> orders;
  for (const char* name : {"xyz", "xzy", "yxz", "yzx", "zxy", "zyx"})
    orders.push_back(*ParseEulerOrder(name));
  return orders;
}

TEST(EulerAngles, ParsesOrders) {
  EXPECT_EQ(EulerOrderName(*ParseEulerOrder("XZY")), "xzy");
  for (const char* bad : {"", "xx", "xyx", "xyw", "xyzx"}) EXPECT_FALSE(ParseEulerOrder(bad)) << bad;
}

// Any angles in range, every order: angles -> rotation -> the same angles.
TEST(EulerAngles, RoundTripInEveryOrder) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> outer(-3.1, 3.1), middle(-1.5, 1.5);
  for (const EulerOrder& order : AllOrders())
    for (int n = 0; n < 200; ++n) {
      const Eigen::Vector3d angles(outer(rng), middle(rng), outer(rng));
      const Eigen::Vector3d back = EulerAnglesFromQuaternion(QuaternionFromEulerAngles(angles, order), order);
      EXPECT_LT((back - angles).cwiseAbs().maxCoeff(), kTolerance) << EulerOrderName(order);
    }
}

// One angle alone is that angle about that axis, in its slot.
TEST(EulerAngles, SingleAxisRotationsLandInTheirSlot) {
  for (const EulerOrder& order : AllOrders())
    for (int slot = 0; slot < 3; ++slot) {
      const Eigen::Quaterniond q(Eigen::AngleAxisd(0.3, Eigen::Vector3d::Unit(order[slot])));
      Eigen::Vector3d expected = Eigen::Vector3d::Zero();
      expected[slot] = 0.3;
      EXPECT_LT((EulerAnglesFromQuaternion(q, order) - expected).cwiseAbs().maxCoeff(), kTolerance);
    }
}

// At the middle angle's +-90 degrees the rotation is still reproduced (angle3 = 0).
TEST(EulerAngles, GimbalLockKeepsTheRotation) {
  for (const EulerOrder& order : AllOrders())
    for (const double b : {M_PI / 2, -M_PI / 2}) {
      const Eigen::Quaterniond q = QuaternionFromEulerAngles({0.4, b, -0.2}, order);
      const Eigen::Vector3d angles = EulerAnglesFromQuaternion(q, order);
      EXPECT_EQ(angles[2], 0);
      EXPECT_LT(QuaternionFromEulerAngles(angles, order).angularDistance(q), 1e-6) << EulerOrderName(order);
    }
}

}  // namespace
}  // namespace mocap
