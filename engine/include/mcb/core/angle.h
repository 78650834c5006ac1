#pragma once
// Angle helpers. Every angle difference in the engine goes through WrapAngle: [-pi, pi).
#include <cmath>
#include <numbers>

namespace mcb {

// Wraps an angle in radians into [-pi, pi). Exact for inputs already in range.
inline double WrapAngle(double a_rad) {
  constexpr double kPi = std::numbers::pi;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (a_rad >= -kPi && a_rad < kPi) return a_rad;
  double w = std::fmod(a_rad + kPi, kTwoPi);
  if (w < 0.0) w += kTwoPi;
  w -= kPi;
  return w >= kPi ? -kPi : w;
}

// a - b wrapped into [-pi, pi).
inline double AngleDiff(double a_rad, double b_rad) { return WrapAngle(a_rad - b_rad); }

}  // namespace mcb
