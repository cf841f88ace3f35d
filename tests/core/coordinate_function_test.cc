#include "core/coordinate_function.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <ceres/jet.h>
#include <gtest/gtest.h>

namespace mocap {
namespace {

// Spline arithmetic is a few dozen flops on values of order 1: rounding stays far below 1e-12.
constexpr double kExactTol = 1e-12;
// Central differences with step h have truncation error h^2 |f'''| / 6; with h = 1e-6 and |f'''| of order 10
// (the test functions) that is ~1e-11, and rounding eps |f| / h ~ 2e-10: 1e-8 bounds both.
constexpr double kFiniteDifferenceTol = 1e-8;
constexpr double kDerivativeStep = 1e-6;

double Cubic(double x) { return 0.5 - 1.25 * x + 0.75 * x * x + 0.2 * x * x * x; }

std::vector<double> Knots() { return {-2.0, -1.3, -0.4, 0.1, 0.9, 1.7, 2.5}; }

double Eval(const CoordinateFunction& f, double q) { return f(&q); }

TEST(CoordinateFunction, ConstantAndLinear) {
  const double q[2] = {0.3, -1.5};
  EXPECT_EQ(CoordinateFunction::Constant(2.5)(q), 2.5);
  EXPECT_EQ(CoordinateFunction::Linear(1, 2.0, 0.25)(q), 2.0 * -1.5 + 0.25);
  EXPECT_EQ(CoordinateFunction().type(), CoordinateFunctionType::kConstant);
}

TEST(CoordinateFunction, SplinesInterpolateTheirKnots) {
  const std::vector<double> x = Knots();
  std::vector<double> y;
  for (double v : x) y.push_back(std::sin(3 * v));
  for (auto end : {SplineEndCondition::kSimm, SplineEndCondition::kNatural}) {
    const CoordinateFunction f = CoordinateFunction::Spline(0, x, y, end);
    for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(Eval(f, x[i]), y[i], kExactTol) << i;
  }
}

// FMM's end conditions match the third derivative of the cubic through four end knots, so a cubic is the
// spline of its own samples: the spline must equal it everywhere inside.
TEST(CoordinateFunction, SimmSplineReproducesACubic) {
  const std::vector<double> x = Knots();
  std::vector<double> y;
  for (double v : x) y.push_back(Cubic(v));
  const CoordinateFunction f = CoordinateFunction::Spline(0, x, y, SplineEndCondition::kSimm);
  for (double q = -2.0; q <= 2.5; q += 0.037) EXPECT_NEAR(Eval(f, q), Cubic(q), 1e-11) << q;
}

// The natural spline reproduces a line, and its second derivative vanishes at both ends.
TEST(CoordinateFunction, NaturalSplineReproducesALineAndIsStraightAtTheEnds) {
  const std::vector<double> x = Knots();
  std::vector<double> line;
  for (double v : x) line.push_back(0.3 * v - 0.1);
  const CoordinateFunction f = CoordinateFunction::Spline(0, x, line, SplineEndCondition::kNatural);
  for (double q = -2.0; q <= 2.5; q += 0.05) EXPECT_NEAR(Eval(f, q), 0.3 * q - 0.1, kExactTol) << q;

  std::vector<double> y;
  for (double v : x) y.push_back(Cubic(v));
  const CoordinateFunction g = CoordinateFunction::Spline(0, x, y, SplineEndCondition::kNatural);
  // Second differences over h cover f'' to O(h); with h = 1e-4 and |f'''| of order 10: 1e-3 bounds it, and the
  // cubic's own f'' at the ends (1.5 + 1.2 x: -0.9 and 4.5) is far larger.
  constexpr double kH = 1e-4, kSecondDerivativeTol = 1e-2;
  for (double end : {x.front(), x.back()}) {
    const double inside = end == x.front() ? end + kH : end - kH;
    const double inside2 = end == x.front() ? end + 2 * kH : end - 2 * kH;
    EXPECT_NEAR((Eval(g, end) - 2 * Eval(g, inside) + Eval(g, inside2)) / (kH * kH), 0, kSecondDerivativeTol);
  }
}

TEST(CoordinateFunction, SplinesContinueAsLinesOutsideTheirKnots) {
  const std::vector<double> x = Knots();
  std::vector<double> y;
  for (double v : x) y.push_back(std::cos(v));
  const CoordinateFunction f = CoordinateFunction::Spline(0, x, y);
  for (double end : {x.front(), x.back()}) {
    const double sign = end == x.front() ? -1 : 1;
    const double slope = (Eval(f, end) - Eval(f, end - sign * kDerivativeStep)) / kDerivativeStep * sign;
    for (double d : {0.1, 0.5, 2.0}) {
      EXPECT_NEAR(Eval(f, end + sign * d), Eval(f, end) + slope * sign * d, 1e-6) << end << " " << d;
    }
  }
}

TEST(CoordinateFunction, JetDerivativeMatchesFiniteDifferences) {
  const std::vector<double> x = Knots();
  std::vector<double> y;
  for (double v : x) y.push_back(std::sin(2 * v) + 0.1 * v);
  for (auto end : {SplineEndCondition::kSimm, SplineEndCondition::kNatural}) {
    const CoordinateFunction f = CoordinateFunction::Spline(1, x, y, end);
    for (double q : {-2.7, -1.9, -0.4, 0.33, 1.0, 2.49, 3.1}) {
      using Jet = ceres::Jet<double, 2>;
      const Jet qj[2] = {Jet(0.7, 0), Jet(q, 1)};
      const Jet value = f(qj);
      const double qa[2] = {0.7, q + kDerivativeStep}, qb[2] = {0.7, q - kDerivativeStep};
      const double qd[2] = {0.7, q};
      EXPECT_EQ(value.a, f(qd));
      EXPECT_NEAR(value.v[1], (f(qa) - f(qb)) / (2 * kDerivativeStep), kFiniteDifferenceTol) << q;
      EXPECT_EQ(value.v[0], 0);
    }
  }
}

TEST(CoordinateFunction, ScaledMultipliesEveryType) {
  const double q = 0.4;
  const std::vector<double> x = Knots();
  std::vector<double> y;
  for (double v : x) y.push_back(std::exp(v / 3));
  for (const CoordinateFunction& f : {CoordinateFunction::Constant(1.5), CoordinateFunction::Linear(0, 2, -1),
                                      CoordinateFunction::Spline(0, x, y)}) {
    EXPECT_NEAR(f.Scaled(1.3)(&q), 1.3 * f(&q), kExactTol);
  }
}

TEST(CoordinateFunction, BadSplinesAreRejected) {
  EXPECT_THROW(CoordinateFunction::Spline(0, {0.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(CoordinateFunction::Spline(0, {0.0, 1.0}, {1.0}), std::invalid_argument);
  EXPECT_THROW(CoordinateFunction::Spline(0, {0.0, 0.0, 1.0}, {1.0, 2.0, 3.0}), std::invalid_argument);
  EXPECT_THROW(CoordinateFunction::Spline(0, {0.0, NAN}, {1.0, 2.0}), std::invalid_argument);
  EXPECT_THROW(CoordinateFunction::Spline(-1, {0.0, 1.0}, {1.0, 2.0}), std::invalid_argument);
}

}  // namespace
}  // namespace mocap
