#pragma once
// Angle units. Inside the code everything is SI and radians; degrees appear only at the edges
// (scene keys ending in _deg, CSV columns ending in _deg).

#include <numbers>

namespace eyecatch {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDegToRad = kPi / 180.0;
inline constexpr double kRadToDeg = 180.0 / kPi;
inline constexpr double kArcminToRad = kDegToRad / 60.0;

constexpr double DegToRad(double deg) { return deg * kDegToRad; }
constexpr double RadToDeg(double rad) { return rad * kRadToDeg; }

}  // namespace eyecatch
