#pragma once
// The minimum-jerk bell of the report's Eq. (2): the speed of a unit-displacement submovement on
// t0 < t < tf,
//   v(t0, t, tf) = 30 (t - t0)^2 (t - tf)^2 / (tf - t0)^5,
// whose integral is the position 10 s^3 - 15 s^4 + 6 s^5 with s = (t - t0) / (tf - t0). It peaks at
// 1.875 / (tf - t0) at the midpoint and has zero velocity and acceleration at both ends.

namespace eyecatch::motor {

// Fraction of the displacement done by time t (0 before t0, 1 after tf).
double MinJerkPosition(double t0, double tf, double t);
// Eq. (2): velocity of a unit displacement (1/s).
double MinJerkVelocity(double t0, double tf, double t);
double MinJerkAcceleration(double t0, double tf, double t);

}  // namespace eyecatch::motor
