// core/units.h — the one place where units are converted (guide, section 3: SI inside, other units only at
// file and command-line edges).
//
// Angles: radians inside; files and options in degrees carry "_deg" and go through DegToRad / RadToDeg.
// Lengths: metres inside; a file's length unit ("mm", "cm", "dm", "m", "in", "ft", as C3D's POINT:UNITS and
// TRC's Units store it) gives its metres per unit through MetresPerUnit.
#pragma once

#include <numbers>
#include <optional>
#include <string_view>

namespace mocap {

inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

constexpr double DegToRad(double degrees) { return degrees * kRadPerDeg; }
constexpr double RadToDeg(double radians) { return radians * kDegPerRad; }

// Metres per unit of a length-unit name: mm 1e-3, cm 1e-2, dm 0.1, m 1, in 0.0254, ft 0.3048. Case and
// surrounding whitespace are ignored ("MM ", as some C3D writers pad it). std::nullopt for any other name;
// the caller decides whether that is an error or a reported fallback.
std::optional<double> MetresPerUnit(std::string_view unit);

}  // namespace mocap
