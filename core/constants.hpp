#pragma once
// The one pi and the one pair of degree factors. Angles are radians inside georeg; degrees exist
// only at the edges (files, options, reports) and are converted there with these.

namespace georeg {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kRadPerDeg = kPi / 180.0;
inline constexpr double kDegPerRad = 180.0 / kPi;

}  // namespace georeg
