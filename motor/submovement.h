#pragma once
// A movement as a superposition of minimum-jerk submovements, the report's Eq. (3):
//   u(t) = u_0 + sum_i b_i P(t_i0, t_if, t),   du/dt = sum_i b_i v(t_i0, t, t_if),
// where P is the integral of Eq. (2) (motor/min_jerk.h). A new submovement toward a destination g_i has
// b_i = g_i - g_{i-1}: the new destination minus the previous submovement's destination, not minus the
// current position, so overlapping submovements blend and the movement ends exactly at the last
// destination. Vectors of any fixed dimension (gaze angles, head gaze vectors, hand positions); rotations
// are in motor/rotation_submovement.h.
//
// A submovement's bell is Eq. (2) unless it says otherwise: the report turns the hand from its home to
// its ready orientation with a velocity "small at first half and faster at second half", which is the
// late-peaked bell P(s) = 5 s^4 - 4 s^5, v = 20 s^3 (1 - s) / T (19% of the way done at half time, peak
// at s = 3/4, zero velocity at both ends).

#include <vector>

#include <Eigen/Core>

#include "motor/min_jerk.h"

namespace eyecatch::motor {

enum class Profile { kMinJerk, kLatePeak };

// Fraction of the displacement done by t, and its rate (1/s), for a bell on [t0, tf].
inline double ProfilePosition(Profile profile, double t0, double tf, double t) {
  if (profile == Profile::kMinJerk) return MinJerkPosition(t0, tf, t);
  if (t <= t0) return 0.0;
  if (t >= tf) return 1.0;
  const double s = (t - t0) / (tf - t0), s2 = s * s;
  return s2 * s2 * (5.0 - 4.0 * s);
}
inline double ProfileVelocity(Profile profile, double t0, double tf, double t) {
  if (profile == Profile::kMinJerk) return MinJerkVelocity(t0, tf, t);
  if (t <= t0 || t >= tf) return 0.0;
  const double s = (t - t0) / (tf - t0);
  return 20.0 * s * s * s * (1.0 - s) / (tf - t0);
}

template <int D>
struct Submovement {
  using Vector = Eigen::Matrix<double, D, 1>;
  double t0_s = 0.0;
  double tf_s = 0.0;
  Vector b = Vector::Zero();
  Profile profile = Profile::kMinJerk;
};

template <int D>
class SubmovementSequence {
 public:
  using Vector = Eigen::Matrix<double, D, 1>;

  explicit SubmovementSequence(const Vector& origin = Vector::Zero()) : origin_(origin), destination_(origin) {}

  // Starts a submovement at t0 lasting `duration` toward `destination` (Eq. 3's rule for b).
  const Submovement<D>& MoveTo(double t0, double duration, const Vector& destination,
                               Profile profile = Profile::kMinJerk) {
    Submovement<D> s;
    s.t0_s = t0;
    s.tf_s = t0 + duration;
    s.b = destination - destination_;
    s.profile = profile;
    destination_ = destination;
    submovements_.push_back(s);
    return submovements_.back();
  }

  Vector Position(double t) const {
    Vector u = origin_;
    for (const auto& s : submovements_) u += s.b * ProfilePosition(s.profile, s.t0_s, s.tf_s, t);
    return u;
  }
  Vector Velocity(double t) const {
    Vector v = Vector::Zero();
    for (const auto& s : submovements_) v += s.b * ProfileVelocity(s.profile, s.t0_s, s.tf_s, t);
    return v;
  }
  // True while any submovement is under way at t.
  bool Moving(double t) const {
    for (const auto& s : submovements_) {
      if (t > s.t0_s && t < s.tf_s) return true;
    }
    return false;
  }

  const Vector& origin() const { return origin_; }
  const Vector& destination() const { return destination_; }  // where the movement ends
  const std::vector<Submovement<D>>& submovements() const { return submovements_; }

 private:
  Vector origin_;
  Vector destination_;
  std::vector<Submovement<D>> submovements_;
};

}  // namespace eyecatch::motor
