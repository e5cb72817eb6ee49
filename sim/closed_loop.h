#pragma once
// The closed loop: one trial, tick by tick. This is the one place where the stages meet.
//
// Step() at time t:
//   1. world:    the true ball at t (in flight, or held in the palm after the catch);
//   2. render:   the eye frame from the eye pose X_WE(t) over the exposure (ball hidden inside
//                perception.occlusions); with two eyes (eye.binocular) the other eye's frame too, that
//                eye interocular_m away verging on the dominant one's line of sight (motor/vergence.h);
//   3. detect:   perception on that image with the camera model, X_WE(t) and the gate predicted
//                from the estimate -> a measurement, or a reason for none (the loop goes on); with two
//                eyes the other eye's detection triangulates a range that is fused with the one from
//                size (perception/stereo_depth.h), the dominant eye's measurement otherwise unchanged;
//   4. estimate: predict to t; the frame's measurement joins the visual delay line
//                (perception.latency_s) and those due reach the tracker, which applies each at its
//                own time unless its NIS fails the gate (predict only when none arrives); a frame taken
//                from suppression_before_s before a saccade's onset to suppression_after_s after its
//                end never reaches it (saccadic suppression, decided on delivery, when every saccade
//                that can suppress it is known as long as the delay is at least suppression_before_s);
//   5. plan:     gaze (pursuit, and motor programs on the visuomotor cycle once the estimate is
//                certain enough), head and hand re-planned at every program, saccade or not; the
//                hand's decision variable is evaluated every tick (nothing to plan before the first
//                estimate);
//   6. move:     the next step is 10 ms before pursuit begins and while a saccade runs, 20 ms
//                otherwise; the palm target (position and normal) at t + dt is solved by IK from the
//                current posture, the head follows its submovements, the eye turns in the head to
//                hold the gaze;
//   7. contact:  the true ball and the palm over [t, t + dt] (sim/trial_outcome.h): caught when the
//                ball comes into the palm facing it while the grasp closes, else touched but dropped
//                or, at the end, missed, each with its reason;
//   8. log:      the tick's record (truth is read here for scoring only).
// Numerical guards: a non-finite estimate, gaze, hand target or posture ends the trial with outcome
// numerical_failure and a reason naming the stage and the time; nothing moves on garbage.
// The trial ends after_catch_s after the ball met the hand, when a free ball reaches the ground, or
// at duration_s.

#include <memory>
#include <optional>
#include <string>

#include "core/choice.h"
#include "core/frame_metadata.h"
#include "render/eye_renderer.h"
#include "scenes/scene.h"
#include "sim/trial_result.h"

namespace eyecatch::sim {

// One third-person frame's scene state and request.
struct ThirdPersonShot {
  render::Exposure exposure;
  render::FrameRequest request;
};

// The stages ClosedLoop::InjectFault can turn NaN.
enum class FaultStage { kHandTarget, kGaze };

// A fault to inject, as the command line writes it: "STAGE@T" (e.g. gaze@0.5).
struct InjectedFault {
  FaultStage stage = FaultStage::kGaze;
  double t_s = 0.0;
};
// Parses "STAGE@T"; throws InputError naming `argument` on bad text.
InjectedFault ParseInjectedFault(const std::string& text, const std::string& argument);

class ClosedLoop {
 public:
  explicit ClosedLoop(const scenes::Scene& scene);
  ~ClosedLoop();

  // Runs one tick; false once the trial is over.
  bool Step();
  bool done() const;
  double t_s() const;

  // Eye frames also carry depth and object-id AOVs (datasets).
  void set_eye_aovs(bool on);
  // For tests of the numerical guards: from time t_s on, `stage` turns NaN once. The loop must then
  // end the trial with outcome numerical_failure and a reason, never move on garbage.
  void InjectFault(FaultStage stage, double t_s);
  // The last tick's eye frame, its metadata, and its record (truth included: for labels and scores).
  const render::Frame& eye_frame() const;
  const TickRecord& last_tick() const;
  FrameMetadata eye_metadata() const;
  // With two eyes (eye.binocular) the other eye's frame of the same tick, else nullptr; its metadata
  // (its own pose; its pixel streams are keyed apart from the dominant eye's).
  const render::Frame* other_eye_frame() const;
  FrameMetadata other_eye_metadata() const;
  // A third-person frame of the current state (the last tick's, which eye_frame() shows), on the
  // loop's own renderer; or what that frame shows, for a renderer of its own on another thread
  // (RenderThirdPerson below gives the same bytes).
  render::Frame RenderThirdPerson();
  ThirdPersonShot third_person_shot() const;

  // The summary so far (complete once done()).
  TrialResult Result() const;
  const StageTiming& timing() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// Renders `shot` on `renderer`, which must be built from the same scene (render::Renderer(scene, body)).
render::Frame RenderThirdPerson(render::Renderer& renderer, const scenes::ThirdPersonOptions& third_person,
                                const ThirdPersonShot& shot);

}  // namespace eyecatch::sim

namespace eyecatch {
template <>
struct ChoiceNames<sim::FaultStage> {
  static constexpr std::array<std::string_view, 2> kNames{"hand_target", "gaze"};
};
}  // namespace eyecatch
