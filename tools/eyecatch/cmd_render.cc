// eyecatch render SCENE --time T [--gaze AZ,EL | --gaze X,Y,Z] [--saccade-from AZ,EL] --out IMG
//                [--third-person IMG] [--frame N]: one eye frame and its AOVs at time T.
//
// The character stands in its rest posture with the head turned toward the gaze (within the neck's
// range); the eye sits in its socket and looks along the gaze: by default straight at the ball's true
// position at T. With eye.exposure_s > 0 the shutter is open over [T - exposure, T]: the ball moves
// along its flight, and with --saccade-from the eye turns at constant speed from that gaze to the
// final one, so the frame shows a saccade's blur. Writes IMG (sRGB PNG), IMG's stem + .depth.exr
// (metres along the centre ray) and + .ids.exr (0 background, 1 ball, 2 body, 3 distractor), each with
// the camera model, the eye pose X_WE, time, exposure, seed, frame and Embree ISA in its metadata.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "core/frame_metadata.h"
#include "core/parse_number.h"
#include "core/rotation.h"
#include "core/units.h"
#include "motor/head_controller.h"
#include "render/eye_camera.h"
#include "render/eye_renderer.h"
#include "render/image_io.h"
#include "scenes/ball_flight.h"
#include "scenes/humanoid.h"
#include "sim/stage_options.h"
#include "tools/eyecatch/commands.h"
#include "tools/eyecatch/scene_args.h"

namespace eyecatch::tools {
namespace {

namespace fs = std::filesystem;

std::vector<double> ParseNumbers(const std::string& text, const std::string& flag) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const std::size_t a = item.find_first_not_of(" \t"), b = item.find_last_not_of(" \t");
    const std::optional<double> x = a == std::string::npos ? std::nullopt : ParseDouble(item.substr(a, b - a + 1));
    if (!x || !std::isfinite(*x)) {
      throw InputError("argument " + flag, "", "expected comma-separated numbers, got '" + text + "'");
    }
    v.push_back(*x);
  }
  return v;
}

// "az,el" in degrees (world azimuth and elevation), or "x,y,z": a point to look at.
struct Gaze {
  std::optional<Eigen::Vector2d> az_el;
  std::optional<Eigen::Vector3d> point;
};
Gaze ParseGaze(const std::string& text, const std::string& flag) {
  const std::vector<double> v = ParseNumbers(text, flag);
  Gaze g;
  if (v.size() == 2) {
    if (std::abs(v[1]) > 90.0) throw InputError("argument " + flag, "", "elevation must be in [-90, 90] degrees");
    g.az_el = Eigen::Vector2d(DegToRad(v[0]), DegToRad(v[1]));
  } else if (v.size() == 3) {
    g.point = Eigen::Vector3d(v[0], v[1], v[2]);
  } else {
    throw InputError("argument " + flag, "", "expected AZ,EL (degrees) or X,Y,Z (a point), got '" + text + "'");
  }
  return g;
}

// The rest posture with the head turned toward `target_W` (within the neck's range), and the eye in
// its socket looking at it.
struct Body {
  scenes::HumanoidPose pose;
  Eigen::Isometry3d X_WE;
};
Body PoseLookingAlong(const scenes::Scene& scene, const scenes::Humanoid& humanoid, const Eigen::Vector3d& dir_W) {
  const motor::HeadOptions head = sim::HeadOptionsFor(scene);
  scenes::JointVector q = humanoid.rest();
  scenes::HumanoidPose pose = humanoid.ForwardKinematics(q);
  Eigen::Vector2d q_head = motor::HeadController::AnglesOf(pose.X_WL[scenes::kTorso].linear().transpose() * dir_W);
  q_head = q_head.cwiseMax(head.lower).cwiseMin(head.upper);
  q[scenes::kNeckYaw] = q_head.x();
  q[scenes::kNeckPitch] = q_head.y();
  Body b;
  b.pose = humanoid.ForwardKinematics(q);
  b.X_WE = b.pose.X_WL[scenes::kHead] * humanoid.X_HE0();
  const Eigen::Vector2d d = AzElFromDirection(dir_W);
  b.X_WE.linear() = RotationFromAzEl(d.x(), d.y());
  return b;
}

Eigen::Vector3d GazeDirection(const Gaze& g, const scenes::Scene& scene, const scenes::Humanoid& humanoid,
                              const Eigen::Vector3d& ball_W) {
  if (g.az_el) return DirectionFromAzEl(g.az_el->x(), g.az_el->y());
  const Eigen::Vector3d target = g.point.value_or(ball_W);
  // The eye's position depends on where the head turns: two passes settle it.
  Eigen::Vector3d eye = PoseLookingAlong(scene, humanoid, Eigen::Vector3d::UnitX()).X_WE.translation();
  for (int pass = 0; pass < 2; ++pass) {
    if ((target - eye).norm() < 1e-6) throw InputError("argument --gaze", "", "the point is at the eye");
    eye = PoseLookingAlong(scene, humanoid, (target - eye).normalized()).X_WE.translation();
  }
  return (target - eye).normalized();
}

std::string WithSuffix(const std::string& path, const std::string& suffix) {
  const fs::path p(path);
  return (p.parent_path() / (p.stem().string() + suffix)).string();
}

struct RenderArgs {
  SceneArgs scene;
  double time_s = 0.0;
  std::string gaze, saccade_from, out, third_person;
  std::uint64_t frame = 0;
};

// The arguments checked against the scene: the paths' kinds, the time within the flight's horizon and
// the gazes parsed (the saccade's start as AZ,EL only).
struct RenderRequest {
  double t = 0.0, horizon = 0.0;
  Gaze gaze;
  std::optional<Gaze> from;
};
RenderRequest CheckArgs(const RenderArgs& a, const scenes::Scene& scene) {
  if (fs::path(a.out).extension() != ".png") throw InputError("argument --out", "", "expected a .png path");
  if (!a.third_person.empty() && fs::path(a.third_person).extension() != ".png") {
    throw InputError("argument --third-person", "", "expected a .png path");
  }
  RenderRequest r;
  r.t = a.time_s;
  r.horizon = scene.duration_s + 1.0;
  if (!(r.t >= 0.0 && r.t <= r.horizon)) {
    throw InputError("argument --time", "", "must be in [0, duration_s + 1] = [0, " + std::to_string(r.horizon) + "]");
  }
  if (!a.gaze.empty()) r.gaze = ParseGaze(a.gaze, "--gaze");
  if (!a.saccade_from.empty()) {
    r.from = ParseGaze(a.saccade_from, "--saccade-from");
    if (!r.from->az_el) throw InputError("argument --saccade-from", "", "expected AZ,EL in degrees");
  }
  return r;
}

// The body posed toward the gaze and the eye aimed from where it ended up (its centre of rotation does
// not move with the eye).
Body AimedBody(const RenderRequest& r, const scenes::Scene& scene, const scenes::Humanoid& humanoid,
               const Eigen::Vector3d& ball_W) {
  Body body = PoseLookingAlong(scene, humanoid, GazeDirection(r.gaze, scene, humanoid, ball_W));
  if (!r.gaze.az_el) {
    const Eigen::Vector2d d = AzElFromDirection(r.gaze.point.value_or(ball_W) - body.X_WE.translation());
    body.X_WE.linear() = RotationFromAzEl(d.x(), d.y());
  }
  return body;
}

// The exposure over [t - eye.exposure_s, t]: the ball along its flight, the eye still or, with a
// saccade's start, turning at constant speed from it to the gaze.
render::Exposure RenderExposure(const RenderRequest& r, const scenes::Scene& scene, const scenes::BallFlight& flight,
                                const Body& body, bool visible) {
  const double t = r.t, exposure_s = scene.eye.exposure_s;
  const Eigen::Quaterniond q_close(body.X_WE.linear());
  const Eigen::Quaterniond q_open =
      r.from ? Eigen::Quaterniond(RotationFromAzEl(r.from->az_el->x(), r.from->az_el->y())) : q_close;
  const int steps = exposure_s > 0.0 ? scene.eye.exposure_steps : 1;
  return render::Exposure::Sampled(steps, [&](int k) -> render::Exposure::Keyframe {
    const double f = k == steps - 1 ? 1.0 : static_cast<double>(k) / (steps - 1);  // of the exposure, 1 at close
    render::SceneState s;
    s.p_WBall = flight.PositionAt(k == steps - 1 ? t : t - exposure_s * (1.0 - f));  // before the release too, as the loop
    s.ball_visible = visible;
    s.X_WL = body.pose.X_WL;
    Eigen::Isometry3d X = body.X_WE;
    // Without a saccade the eye stays put, exactly: a quaternion round trip would move it by 1e-17,
    // and the renderer would take the camera as moving (every pixel fully sampled).
    if (r.from && k < steps - 1) X.linear() = q_open.slerp(f, q_close).toRotationMatrix();
    return {X, s};
  });
}

render::Frame RenderThirdPerson(render::Renderer& renderer, const scenes::Scene& scene, render::Exposure e,
                                std::uint64_t frame) {
  e.X_WC_open = e.X_WC_close = render::ThirdPersonPose(scene.third_person);
  e.X_WC_inner.assign(e.inner.size(), e.X_WC_close);
  render::FrameRequest request;
  request.view = render::View::kThirdPerson;
  request.samples_per_pixel = scene.third_person.samples_per_pixel;
  request.frame_index = (1ull << 40) + frame;
  return renderer.Render(render::ThirdPersonCamera(scene.third_person), e, request);
}

void CreateParentDirectory(const std::string& path) {
  if (const fs::path dir = fs::path(path).parent_path(); !path.empty() && !dir.empty()) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw InputError(path, "", "cannot create the directory: " + ec.message());
  }
}

// The eye frame and its AOVs, and the third-person view when asked, each with its metadata.
void WriteFrames(const RenderArgs& a, const scenes::Scene& scene, const FrameMetadata& md, const render::Frame& frame,
                 const std::optional<render::Frame>& third) {
  Attributes attributes = md.ToAttributes();  // the sensor's noise follows (always written here)
  attributes.emplace_back("eyecatch:view", "eye");
  attributes.emplace_back("eyecatch:samples_per_pixel", std::to_string(scene.eye.samples_per_pixel));
  attributes.emplace_back("eyecatch:light_level", std::to_string(scene.eye.light_level));
  attributes.emplace_back("eyecatch:read_noise_e", std::to_string(scene.eye.read_noise_e));
  CreateParentDirectory(a.out);
  CreateParentDirectory(a.third_person);
  render::WritePng(a.out, frame.rgb, attributes);
  render::WriteDepthExr(WithSuffix(a.out, ".depth.exr"), frame.depth, attributes);
  render::WriteIdExr(WithSuffix(a.out, ".ids.exr"), frame.ids, attributes);
  if (!third) return;
  FrameMetadata tmd = md;
  tmd.camera = render::ThirdPersonCamera(scene.third_person).Describe();
  tmd.X_WE = render::ThirdPersonPose(scene.third_person);
  if (tmd.X_WE_open) tmd.X_WE_open = tmd.X_WE;  // the third-person camera stands still
  Attributes ta = tmd.ToAttributes();
  ta.emplace_back("eyecatch:view", "third_person");
  render::WritePng(a.third_person, third->rgb, ta);
}

void PrintSummary(const scenes::Scene& scene, const CameraModel& camera, const FrameMetadata& md,
                  const Eigen::Vector3d& ball_W, bool visible, const std::string& out) {
  const Eigen::Vector3d p_E = md.X_WE.inverse() * ball_W;
  std::printf("t %.3f s | ball ", md.t_s);
  if (const auto uv = camera.RayToPixel(p_E); uv && visible) {
    std::printf("at (%.2f, %.2f) px", uv->x(), uv->y());
  } else {
    std::printf(visible ? "outside the image" : "occluded");
  }
  std::printf(", %.1f deg off the visual axis, %.2f m | %s %dx%d over %.1f deg", RadToDeg(AngleBetween(p_E, Eigen::Vector3d::UnitX())),
              p_E.norm(), ToString(md.camera.model).c_str(), camera.width(), camera.height(),
              RadToDeg(2 * camera.HalfFieldOfView()));
  if (md.camera.model == CameraKind::kFoveated) std::printf(" (centre pixel %.2f arcmin)", scene.eye.mar0_arcmin);
  std::printf(", %d spp, exposure %.4f s | isa %s -> %s\n", scene.eye.samples_per_pixel, md.exposure_s,
              md.embree_isa.c_str(), out.c_str());
}

void RunRender(const RenderArgs& a) {
  const scenes::Scene scene = a.scene.Load();
  const RenderRequest r = CheckArgs(a, scene);
  const scenes::Humanoid humanoid(scene.character);
  const scenes::BallFlight flight(scene.ball, r.horizon);
  const std::unique_ptr<CameraModel> camera = render::MakeEyeCamera(scene.eye);
  const Eigen::Vector3d ball_W = flight.PositionAt(r.t);
  const Body body = AimedBody(r, scene, humanoid, ball_W);
  bool visible = true;
  for (const auto& iv : scene.perception.occlusions) visible = visible && !iv.Contains(r.t);
  const render::Exposure e = RenderExposure(r, scene, flight, body, visible);

  render::Renderer renderer(scene, humanoid);
  render::FrameRequest request = render::EyeFrameRequest(scene.eye, a.frame);
  request.aovs = true;
  const render::Frame frame = renderer.Render(*camera, e, request);
  std::optional<render::Frame> third;
  if (!a.third_person.empty()) third = RenderThirdPerson(renderer, scene, e, a.frame);

  FrameMetadata md;
  md.camera = camera->Describe();
  md.X_WE = body.X_WE;
  md.t_s = r.t;
  md.exposure_s = scene.eye.exposure_s;
  if (md.exposure_s > 0.0) md.X_WE_open = e.X_WC_open;
  md.seed = scene.seed;
  md.frame = a.frame;
  md.embree_isa = renderer.isa();
  WriteFrames(a, scene, md, frame, third);
  PrintSummary(scene, *camera, md, ball_W, visible, a.out);
}

}  // namespace

void AddRenderCommand(CLI::App& app, ExitCode& exit_code) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "render one eye frame (PNG) and its depth and id AOVs (EXR) at a time");
  args->scene.Register(*cmd, true);
  cmd->add_option("--time", args->time_s, "time T in seconds after release")->required();
  cmd->add_option("--gaze", args->gaze, "AZ,EL in degrees, or X,Y,Z to look at; default: the ball at T");
  cmd->add_option("--saccade-from", args->saccade_from,
                  "AZ,EL in degrees: the eye turns from here to the gaze during the exposure (eye.exposure_s)");
  cmd->add_option("--out", args->out, "the eye frame, a .png; the AOVs go next to it")->required();
  cmd->add_option("--third-person", args->third_person, "also render the third-person view (third_person.*) here");
  cmd->add_option("--frame", args->frame, "frame index keying the random streams")->capture_default_str();
  cmd->callback([args, &exit_code] {
    RunRender(*args);
    exit_code = 0;
  });
}

}  // namespace eyecatch::tools
