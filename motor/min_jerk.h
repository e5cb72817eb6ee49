#pragma once
// The minimum-jerk bell of the report's Eq. (2): the speed of a unit-displacement submovement on
// t0 < t < tf,
//   v(t0, t, tf) = 30 (t - t0)^2 (t - tf)^2 / (tf - t0)^5,
// whose integral is the position 10 s^3 - 15 s^4 + 6 s^5 with s = (t - t0) / (tf - t0). It peaks at
// 1.875 / (tf - t0) at the midpoint and has zero velocity and acceleration at both ends.
//
// MinJerkVelocityT and MinJerkPositionT are the same bell and its integral templated on the scalar, so that the submovement decomposition
// (motor/submovement_decomposition.h) differentiates Eq. (2) itself with Ceres' Jets. Outside [t0, tf]
// it is zero; the bell and its first derivatives vanish at both ends, so the fit sees a C1 function
// of onset and duration.

namespace eyecatch::motor {

// Fraction of the displacement done by time t (0 before t0, 1 after tf).
double MinJerkPosition(double t0, double tf, double t);
// Eq. (2): velocity of a unit displacement (1/s).
double MinJerkVelocity(double t0, double tf, double t);
double MinJerkAcceleration(double t0, double tf, double t);

// Eq. (2) with onset t0 and duration T (> 0) as the unknowns, at a known sample time t.
template <typename Scalar>
Scalar MinJerkVelocityT(const Scalar& t0, const Scalar& T, double t) {
  const Scalar a = Scalar(t) - t0;  // time since onset
  const Scalar b = a - T;           // time to the end (negative inside)
  if (!(a > Scalar(0.0)) || !(b < Scalar(0.0))) return Scalar(0.0);
  const Scalar T2 = T * T;
  return Scalar(30.0) * a * a * b * b / (T2 * T2 * T);
}

// The position of Eq. (2)'s unit submovement (its integral) with onset and duration as the unknowns.
template <typename Scalar>
Scalar MinJerkPositionT(const Scalar& t0, const Scalar& T, double t) {
  const Scalar a = Scalar(t) - t0;
  if (!(a > Scalar(0.0))) return Scalar(0.0);
  if (!(a < T)) return Scalar(1.0);
  const Scalar s = a / T;
  return s * s * s * (Scalar(10.0) + s * (Scalar(-15.0) + Scalar(6.0) * s));
}

}  // namespace eyecatch::motor
