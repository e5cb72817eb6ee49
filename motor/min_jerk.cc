#include "motor/min_jerk.h"

namespace eyecatch::motor {

double MinJerkPosition(double t0, double tf, double t) {
  if (t <= t0) return 0.0;
  if (t >= tf) return 1.0;
  const double s = (t - t0) / (tf - t0);
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

double MinJerkVelocity(double t0, double tf, double t) {
  if (t <= t0 || t >= tf) return 0.0;
  const double T = tf - t0, a = t - t0, b = t - tf;
  return 30.0 * a * a * b * b / (T * T * T * T * T);
}

double MinJerkAcceleration(double t0, double tf, double t) {
  if (t <= t0 || t >= tf) return 0.0;
  const double T = tf - t0, a = t - t0, b = t - tf;
  return 60.0 * a * b * (a + b) / (T * T * T * T * T);
}

}  // namespace eyecatch::motor
