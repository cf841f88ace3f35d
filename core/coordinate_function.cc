#include "core/coordinate_function.h"

#include <cmath>
#include <utility>

#include "core/error.h"

namespace mocap {

const char* CoordinateFunctionTypeName(CoordinateFunctionType type) {
  switch (type) {
    case CoordinateFunctionType::kConstant:
      return "constant";
    case CoordinateFunctionType::kLinear:
      return "linear";
    case CoordinateFunctionType::kSpline:
      return "spline";
  }
  return "?";
}

const char* SplineEndConditionName(SplineEndCondition end) {
  return end == SplineEndCondition::kSimm ? "simm" : "natural";
}

namespace {

struct Coefficients {
  std::vector<double> b, c, d;
};

// Forsythe, Malcolm and Moler's SPLINE: a tridiagonal system for sigma_k = f''(x_k) / 2 (stored in c), with
// the end rows matching the third derivative of the cubic through the four end knots.
Coefficients SimmCoefficients(const std::vector<double>& x, const std::vector<double>& y) {
  const int n = static_cast<int>(x.size());
  std::vector<double> b(n, 0), c(n, 0), d(n, 0);
  if (n == 2) {
    b[0] = b[1] = (y[1] - y[0]) / (x[1] - x[0]);
    return {b, c, d};
  }
  const int last = n - 1;
  // b: diagonal, d: off-diagonal (the interval widths), c: right-hand side (differences of slopes).
  d[0] = x[1] - x[0];
  c[1] = (y[1] - y[0]) / d[0];
  for (int i = 1; i < last; ++i) {
    d[i] = x[i + 1] - x[i];
    b[i] = 2 * (d[i - 1] + d[i]);
    c[i + 1] = (y[i + 1] - y[i]) / d[i];
    c[i] = c[i + 1] - c[i];
  }
  b[0] = -d[0];
  b[last] = -d[n - 2];
  c[0] = c[last] = 0;
  if (n > 3) {
    c[0] = c[2] / (x[3] - x[1]) - c[1] / (x[2] - x[0]);
    c[last] = c[n - 2] / (x[last] - x[n - 3]) - c[n - 3] / (x[n - 2] - x[n - 4]);
    c[0] = c[0] * d[0] * d[0] / (x[3] - x[0]);
    c[last] = -c[last] * d[n - 2] * d[n - 2] / (x[last] - x[n - 4]);
  }
  for (int i = 1; i < n; ++i) {
    const double t = d[i - 1] / b[i - 1];
    b[i] -= t * d[i - 1];
    c[i] -= t * c[i - 1];
  }
  c[last] /= b[last];
  for (int i = n - 2; i >= 0; --i) c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
  b[last] = (y[last] - y[n - 2]) / d[n - 2] + d[n - 2] * (c[n - 2] + 2 * c[last]);
  for (int i = 0; i < last; ++i) {
    b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2 * c[i]);
    d[i] = (c[i + 1] - c[i]) / d[i];
    c[i] *= 3;
  }
  c[last] *= 3;
  d[last] = d[n - 2];
  return {b, c, d};
}

// The natural spline: second derivatives m_k with m_0 = m_n-1 = 0, by the Thomas algorithm.
Coefficients NaturalCoefficients(const std::vector<double>& x, const std::vector<double>& y) {
  const int n = static_cast<int>(x.size());
  std::vector<double> h(n - 1), m(n, 0);
  for (int i = 0; i + 1 < n; ++i) h[i] = x[i + 1] - x[i];
  if (n > 2) {
    std::vector<double> diag(n, 1), upper(n, 0), rhs(n, 0);
    for (int i = 1; i + 1 < n; ++i) {
      diag[i] = 2 * (h[i - 1] + h[i]);
      upper[i] = h[i];
      rhs[i] = 6 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]);
    }
    for (int i = 2; i + 1 < n; ++i) {  // Row i's sub-diagonal entry is h[i-1].
      const double t = h[i - 1] / diag[i - 1];
      diag[i] -= t * upper[i - 1];
      rhs[i] -= t * rhs[i - 1];
    }
    for (int i = n - 2; i >= 1; --i) m[i] = (rhs[i] - upper[i] * m[i + 1]) / diag[i];
  }
  std::vector<double> b(n), c(n), d(n, 0);
  for (int i = 0; i + 1 < n; ++i) {
    b[i] = (y[i + 1] - y[i]) / h[i] - h[i] * (2 * m[i] + m[i + 1]) / 6;
    c[i] = m[i] / 2;
    d[i] = (m[i + 1] - m[i]) / (6 * h[i]);
  }
  const double hl = h[n - 2];
  b[n - 1] = b[n - 2] + 2 * c[n - 2] * hl + 3 * d[n - 2] * hl * hl;
  c[n - 1] = 0;
  return {b, c, d};
}

}  // namespace

CoordinateFunction CoordinateFunction::Constant(double value) {
  MOCAP_CHECK(std::isfinite(value), "constant function: value must be finite");
  CoordinateFunction f;
  f.value_ = value;
  return f;
}

CoordinateFunction CoordinateFunction::Linear(int coordinate, double slope, double intercept) {
  MOCAP_CHECK(coordinate >= 0, "linear function: needs a coordinate");
  MOCAP_CHECK(std::isfinite(slope) && std::isfinite(intercept),
              "linear function: coefficients must be finite");
  CoordinateFunction f;
  f.type_ = CoordinateFunctionType::kLinear;
  f.coordinate_ = coordinate;
  f.slope_ = slope;
  f.intercept_ = intercept;
  return f;
}

CoordinateFunction CoordinateFunction::Spline(int coordinate, std::vector<double> x, std::vector<double> y,
                                              SplineEndCondition end) {
  MOCAP_CHECK(coordinate >= 0, "spline: needs a coordinate");
  MOCAP_CHECK(x.size() == y.size(), "spline: " << x.size() << " x values but " << y.size() << " y values");
  MOCAP_CHECK(x.size() >= 2, "spline: needs at least 2 knots, has " << x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    MOCAP_CHECK(std::isfinite(x[i]) && std::isfinite(y[i]), "spline: knot " << i << " is not finite");
    MOCAP_CHECK(i == 0 || x[i] > x[i - 1], "spline: x must increase strictly (knot " << i << ")");
  }
  CoordinateFunction f;
  f.type_ = CoordinateFunctionType::kSpline;
  f.coordinate_ = coordinate;
  f.end_ = end;
  Coefficients k = end == SplineEndCondition::kSimm ? SimmCoefficients(x, y) : NaturalCoefficients(x, y);
  f.x_ = std::move(x);
  f.y_ = std::move(y);
  f.b_ = std::move(k.b);
  f.c_ = std::move(k.c);
  f.d_ = std::move(k.d);
  return f;
}

CoordinateFunction CoordinateFunction::Scaled(double factor) const {
  MOCAP_CHECK(std::isfinite(factor), "function scale factor must be finite");
  switch (type_) {
    case CoordinateFunctionType::kConstant:
      return Constant(factor * value_);
    case CoordinateFunctionType::kLinear:
      return Linear(coordinate_, factor * slope_, factor * intercept_);
    case CoordinateFunctionType::kSpline:
      break;
  }
  std::vector<double> y = y_;
  for (double& v : y) v *= factor;
  return Spline(coordinate_, x_, std::move(y), end_);
}

bool CoordinateFunction::operator==(const CoordinateFunction& other) const {
  return type_ == other.type_ && coordinate_ == other.coordinate_ && value_ == other.value_ &&
         slope_ == other.slope_ && intercept_ == other.intercept_ && x_ == other.x_ && y_ == other.y_ &&
         end_ == other.end_;
}

}  // namespace mocap
