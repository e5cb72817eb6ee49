#include "sim/observer_stats.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/median.h"
#include "core/rotation.h"
#include "core/units.h"

namespace eyecatch::sim {
namespace {

Eigen::Vector3d Direction(double az_deg, double el_deg) { return DirectionFromAzEl(DegToRad(az_deg), DegToRad(el_deg)); }
Eigen::Vector3d Gaze(const TickRecord& r) { return Direction(r.gaze_az_deg, r.gaze_el_deg); }
Eigen::Vector3d Ball(const TickRecord& r) { return Direction(r.ball_az_deg, r.ball_el_deg); }

// Frame times are whole microseconds: a key that survives the round trip through meas_t_s.
long long Key(double t) { return std::llround(t * 1e6); }

double PursuitGain(const std::vector<TickRecord>& tl) {
  std::vector<double> gains;
  for (std::size_t i = 1; i < tl.size(); ++i) {
    const TickRecord &a = tl[i - 1], &b = tl[i];
    if (a.phase != GazePhase::kPursuit || b.phase != GazePhase::kPursuit || !a.ball_visible ||
        b.hand_phase == HandPhase::kHolding) {
      continue;
    }
    const double dt = b.t_s - a.t_s;
    const double ball = AngleBetween(Ball(a), Ball(b)) / dt, gaze = AngleBetween(Gaze(a), Gaze(b)) / dt;
    if (ball > DegToRad(5.0)) gains.push_back(gaze / ball);
  }
  return Median(gains);
}

}  // namespace

ObserverStats MeasureObserver(const std::vector<TickRecord>& tl, const std::vector<Interval>& saccades,
                              const std::vector<Interval>& hand, double exposure_s) {
  ObserverStats s;
  if (!saccades.empty()) s.first_saccade_s = saccades.front().onset_s;
  std::set<long long> used;
  std::vector<double> delays;
  for (const auto& r : tl) {
    if (!r.meas) continue;
    used.insert(Key(r.meas_t_s + 0.5 * exposure_s));  // the frame's own time
    delays.push_back(r.t_s - r.meas_t_s);
  }
  s.visual_delay_s = Median(delays);
  for (const auto& r : tl) {
    if (r.phase != GazePhase::kSaccade || !r.ball_visible) continue;
    ++s.saccade_frames;
    s.saccade_frames_used += used.count(Key(r.t_s)) ? 1 : 0;
  }
  s.pursuit_gain = PursuitGain(tl);
  if (!saccades.empty()) {
    int with = 0;
    for (const auto& sac : saccades) {
      with += std::any_of(hand.begin(), hand.end(), [&](const Interval& h) { return std::abs(h.onset_s - sac.onset_s) <= 0.02; });
    }
    s.saccades_with_hand_onset = static_cast<double>(with) / saccades.size();
  }
  // The first frame after each blank in flight (the ball hidden, then seen again before the catch).
  std::vector<double> after_blank;
  for (std::size_t i = 1; i < tl.size(); ++i) {
    if (!tl[i - 1].ball_visible && tl[i].ball_visible && tl[i].hand_phase != HandPhase::kHolding) {
      after_blank.push_back(RadToDeg(AngleBetween(Gaze(tl[i]), Ball(tl[i]))));
    }
  }
  if (!after_blank.empty()) s.gaze_error_after_blank_deg = Median(after_blank);
  return s;
}

}  // namespace eyecatch::sim
