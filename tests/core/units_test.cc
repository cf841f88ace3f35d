#include "core/units.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace mocap {
namespace {

TEST(Units, DegreesAndRadians) {
  EXPECT_EQ(DegToRad(180), std::numbers::pi);
  EXPECT_EQ(RadToDeg(std::numbers::pi), 180);
  EXPECT_EQ(DegToRad(0), 0);
  // A round trip through both conversions is exact to the last bit or off by one rounding per step.
  constexpr double kMaxRoundTripErrorDeg = 1e-13;
  for (double deg : {-720.0, -90.0, 0.1, 33.3, 359.9})
    EXPECT_NEAR(RadToDeg(DegToRad(deg)), deg, kMaxRoundTripErrorDeg);
}

TEST(Units, MetresPerUnitKnowsTheFileUnits) {
  EXPECT_EQ(MetresPerUnit("mm"), 1e-3);
  EXPECT_EQ(MetresPerUnit("cm"), 1e-2);
  EXPECT_EQ(MetresPerUnit("dm"), 0.1);
  EXPECT_EQ(MetresPerUnit("m"), 1.0);
  EXPECT_EQ(MetresPerUnit("in"), 0.0254);
  EXPECT_EQ(MetresPerUnit("ft"), 0.3048);
  // C3D writers pad and capitalise.
  EXPECT_EQ(MetresPerUnit(" MM "), 1e-3);
  EXPECT_EQ(MetresPerUnit("M"), 1.0);
}

TEST(Units, MetresPerUnitRejectsOtherNames) {
  EXPECT_FALSE(MetresPerUnit(""));
  EXPECT_FALSE(MetresPerUnit("km"));
  EXPECT_FALSE(MetresPerUnit("millimetres"));
  EXPECT_FALSE(MetresPerUnit("m m"));
}

}  // namespace
}  // namespace mocap
