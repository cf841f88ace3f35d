// core/coordinate_function.h — a scalar function of one joint coordinate, as the transform axes of a
// coordinate-driven joint (OpenSim's CustomJoint, core/kinematic_model.h) use: a constant, a linear function,
// or a cubic spline through knots.
//
//   constant   f(q) = value                              (no coordinate)
//   linear     f(q) = slope * q[c] + intercept           (OpenSim's LinearFunction, coefficients slope intercept)
//   spline     f(q) = the cubic spline through (x_k, y_k) at q[c]; x strictly increasing, at least 2 knots
//
// A spline is piecewise cubic: on [x_k, x_k+1], f = y_k + b_k t + c_k t^2 + d_k t^3 with t = q - x_k; it
// interpolates every knot and is C2. Outside [x_0, x_n-1] it continues as the straight line through the end
// knot with the end slope (OpenSim's SimmSpline does the same). Two end conditions:
//   kSimm     the third derivative at each end matches that of the cubic through the four end knots
//             (Forsythe, Malcolm and Moler, Computer Methods for Mathematical Computations, 1977, 4.4):
//             OpenSim's SimmSpline, the knee's translations in gait2354. It reproduces a cubic exactly.
//             With 2 knots the spline is the line, with 3 the conditions are those of FMM's SPLINE.
//   kNatural  zero second derivative at both ends (OpenSim's NaturalCubicSpline); reproduces a line.
//
// Evaluation is templated on the scalar: a ceres::Jet picks its interval from its scalar part (the
// comparison operators of Jet compare scalar parts) and evaluates the cubic on the Jet, so derivatives are
// exact within an interval (the spline is C2 across knots, so one-sided choices agree at a knot).
//
// The coefficients are computed once at construction; a function is immutable after it.
#pragma once

#include <string>
#include <vector>

namespace mocap {

enum class CoordinateFunctionType { kConstant, kLinear, kSpline };
enum class SplineEndCondition { kSimm, kNatural };

const char* CoordinateFunctionTypeName(CoordinateFunctionType type);  // "constant", "linear", "spline".
const char* SplineEndConditionName(SplineEndCondition end);           // "simm", "natural".

class CoordinateFunction {
 public:
  CoordinateFunction() = default;  // The constant 0.
  static CoordinateFunction Constant(double value);
  static CoordinateFunction Linear(int coordinate, double slope, double intercept);
  // Throws std::invalid_argument when there are fewer than 2 knots, x and y differ in size, a number is not
  // finite or x is not strictly increasing.
  static CoordinateFunction Spline(int coordinate, std::vector<double> x, std::vector<double> y,
                                   SplineEndCondition end = SplineEndCondition::kSimm);

  // factor * f: OpenSim's MultiplierFunction (scaling multiplies the knee's translation functions). Exact
  // for every type: a spline through (x, factor * y) is factor times the spline through (x, y).
  CoordinateFunction Scaled(double factor) const;

  CoordinateFunctionType type() const { return type_; }
  int coordinate() const { return coordinate_; }  // Index into the joint's coordinates; -1 for a constant.
  double value() const { return value_; }         // Constant.
  double slope() const { return slope_; }         // Linear.
  double intercept() const { return intercept_; }
  const std::vector<double>& x() const { return x_; }  // Spline knots.
  const std::vector<double>& y() const { return y_; }
  SplineEndCondition end_condition() const { return end_; }

  // f at the joint's coordinates q (the joint's configuration block).
  template <typename T>
  T operator()(const T* q) const {
    switch (type_) {
      case CoordinateFunctionType::kConstant:
        return T(value_);
      case CoordinateFunctionType::kLinear:
        return T(slope_) * q[coordinate_] + T(intercept_);
      case CoordinateFunctionType::kSpline:
        break;
    }
    const T& s = q[coordinate_];
    const int n = static_cast<int>(x_.size());
    if (s < T(x_.front())) return T(y_.front()) + T(b_.front()) * (s - T(x_.front()));
    if (s > T(x_.back())) return T(y_.back()) + T(b_.back()) * (s - T(x_.back()));
    int lo = 0, hi = n - 1;  // The interval [x_lo, x_lo+1] holding s: x_lo <= s.
    while (hi - lo > 1) {
      const int mid = (lo + hi) / 2;
      if (s < T(x_[mid])) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
    const T t = s - T(x_[lo]);
    return T(y_[lo]) + t * (T(b_[lo]) + t * (T(c_[lo]) + t * T(d_[lo])));
  }

  bool operator==(const CoordinateFunction& other) const;

 private:
  CoordinateFunctionType type_ = CoordinateFunctionType::kConstant;
  int coordinate_ = -1;
  double value_ = 0, slope_ = 0, intercept_ = 0;
  std::vector<double> x_, y_;
  SplineEndCondition end_ = SplineEndCondition::kSimm;
  std::vector<double> b_, c_, d_;  // Per knot; b_.back() is the slope at the last knot.
};

}  // namespace mocap
