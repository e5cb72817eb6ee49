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

}  // namespace

void AddRenderCommand(CLI::App& app, ExitCode& exit_code) {
  struct Args {
    SceneArgs scene;
    double time_s = 0.0;
    std::string gaze, saccade_from, out, third_person;
    std::uint64_t frame = 0;
  };
  auto args = std::make_shared<Args>();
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
    const scenes::Scene scene = args->scene.Load();
    if (fs::path(args->out).extension() != ".png") throw InputError("argument --out", "", "expected a .png path");
    if (!args->third_person.empty() && fs::path(args->third_person).extension() != ".png") {
      throw InputError("argument --third-person", "", "expected a .png path");
    }
    const double horizon = scene.duration_s + 1.0;
    if (!(args->time_s >= 0.0 && args->time_s <= horizon)) {
      throw InputError("argument --time", "", "must be in [0, duration_s + 1] = [0, " + std::to_string(horizon) + "]");
    }
    const Gaze gaze = args->gaze.empty() ? Gaze{} : ParseGaze(args->gaze, "--gaze");
    std::optional<Gaze> from;
    if (!args->saccade_from.empty()) {
      from = ParseGaze(args->saccade_from, "--saccade-from");
      if (!from->az_el) throw InputError("argument --saccade-from", "", "expected AZ,EL in degrees");
    }

    const scenes::Humanoid humanoid(scene.character);
    const scenes::BallFlight flight(scene.ball, horizon);
    const std::unique_ptr<CameraModel> camera = render::MakeEyeCamera(scene.eye);
    const double t = args->time_s, exposure_s = scene.eye.exposure_s;
    const Eigen::Vector3d ball_W = flight.PositionAt(t);
    const Eigen::Vector3d dir_W = GazeDirection(gaze, scene, humanoid, ball_W);
    Body body = PoseLookingAlong(scene, humanoid, dir_W);
    if (!gaze.az_el) {
      // Aim from where the eye ended up (its centre of rotation does not move with the eye).
      const Eigen::Vector2d d = AzElFromDirection(gaze.point.value_or(ball_W) - body.X_WE.translation());
      body.X_WE.linear() = RotationFromAzEl(d.x(), d.y());
    }
    bool visible = true;
    for (const auto& iv : scene.perception.occlusions) visible = visible && !iv.Contains(t);

    // The exposure: keyframes at equal steps over [t - exposure, t].
    render::Exposure e;
    auto state_at = [&](double ti) {
      render::SceneState s;
      s.p_WBall = flight.PositionAt(std::max(0.0, ti));
      s.ball_visible = visible;
      s.X_WL = body.pose.X_WL;
      return s;
    };
    const Eigen::Quaterniond q_close(body.X_WE.linear());
    const Eigen::Quaterniond q_open =
        from ? Eigen::Quaterniond(RotationFromAzEl(from->az_el->x(), from->az_el->y())) : q_close;
    auto eye_at = [&](double f) {  // f: fraction of the exposure, 1 at close
      Eigen::Isometry3d X = body.X_WE;
      // Without a saccade the eye stays put, exactly: a quaternion round trip would move it by 1e-17,
      // and the renderer would take the camera as moving (every pixel fully sampled).
      if (from) X.linear() = q_open.slerp(f, q_close).toRotationMatrix();
      return X;
    };
    e.X_WC_close = body.X_WE;
    e.close = state_at(t);
    if (exposure_s > 0.0) {
      const int steps = scene.eye.exposure_steps;
      e.X_WC_open = eye_at(0.0);
      e.open = state_at(t - exposure_s);
      for (int k = 1; k + 1 < steps; ++k) {
        const double f = static_cast<double>(k) / (steps - 1);
        e.X_WC_inner.push_back(eye_at(f));
        e.inner.push_back(state_at(t - exposure_s * (1.0 - f)));
      }
    } else {
      e.X_WC_open = e.X_WC_close;
      e.open = e.close;
    }

    render::Renderer renderer(scene, humanoid);
    render::FrameRequest request = render::EyeFrameRequest(scene.eye, args->frame);
    request.aovs = true;
    const render::Frame frame = renderer.Render(*camera, e, request);
    std::optional<render::Frame> third;
    if (!args->third_person.empty()) {
      render::Exposure te = e;
      te.X_WC_open = te.X_WC_close = render::ThirdPersonPose(scene.third_person);
      te.X_WC_inner.assign(te.inner.size(), te.X_WC_close);
      render::FrameRequest tr;
      tr.view = render::View::kThirdPerson;
      tr.samples_per_pixel = scene.third_person.samples_per_pixel;
      tr.frame_index = (1ull << 40) + args->frame;
      third = renderer.Render(render::ThirdPersonCamera(scene.third_person), te, tr);
    }

    FrameMetadata md;
    md.camera = camera->Describe();
    md.X_WE = body.X_WE;
    md.t_s = t;
    md.exposure_s = exposure_s;
    if (exposure_s > 0.0) md.X_WE_open = e.X_WC_open;
    md.seed = scene.seed;
    md.frame = args->frame;
    md.embree_isa = renderer.isa();
    Attributes attributes = md.ToAttributes();  // the sensor's noise follows (always written here)
    attributes.emplace_back("eyecatch:view", "eye");
    attributes.emplace_back("eyecatch:samples_per_pixel", std::to_string(scene.eye.samples_per_pixel));
    attributes.emplace_back("eyecatch:light_level", std::to_string(scene.eye.light_level));
    attributes.emplace_back("eyecatch:read_noise_e", std::to_string(scene.eye.read_noise_e));
    for (const std::string& path : {args->out, args->third_person}) {
      if (const fs::path dir = fs::path(path).parent_path(); !path.empty() && !dir.empty()) {
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec) throw InputError(path, "", "cannot create the directory: " + ec.message());
      }
    }
    render::WritePng(args->out, frame.rgb, attributes);
    render::WriteDepthExr(WithSuffix(args->out, ".depth.exr"), frame.depth, attributes);
    render::WriteIdExr(WithSuffix(args->out, ".ids.exr"), frame.ids, attributes);
    if (third) {
      FrameMetadata tmd = md;
      tmd.camera = render::ThirdPersonCamera(scene.third_person).Describe();
      tmd.X_WE = render::ThirdPersonPose(scene.third_person);
      if (tmd.X_WE_open) tmd.X_WE_open = tmd.X_WE;  // the third-person camera stands still
      Attributes ta = tmd.ToAttributes();
      ta.emplace_back("eyecatch:view", "third_person");
      render::WritePng(args->third_person, third->rgb, ta);
    }

    const Eigen::Vector3d p_E = body.X_WE.inverse() * ball_W;
    std::printf("t %.3f s | ball ", t);
    if (const auto uv = camera->RayToPixel(p_E); uv && visible) {
      std::printf("at (%.2f, %.2f) px", uv->x(), uv->y());
    } else {
      std::printf(visible ? "outside the image" : "occluded");
    }
    std::printf(", %.1f deg off the visual axis, %.2f m | %s %dx%d over %.1f deg", RadToDeg(AngleBetween(p_E, Eigen::Vector3d::UnitX())),
                p_E.norm(), ToString(md.camera.model).c_str(), camera->width(), camera->height(),
                RadToDeg(2 * camera->HalfFieldOfView()));
    if (md.camera.model == CameraKind::kFoveated) std::printf(" (centre pixel %.2f arcmin)", scene.eye.mar0_arcmin);
    std::printf(", %d spp, exposure %.4f s | isa %s -> %s\n", scene.eye.samples_per_pixel, exposure_s,
                renderer.isa().c_str(), args->out.c_str());
    exit_code = 0;
  });
}

}  // namespace eyecatch::tools
