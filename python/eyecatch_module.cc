// eyecatch._eyecatch: the C++ simulator for Python (pybind11). The package eyecatch (__init__.py)
// wraps it; see there for the API. The GIL is released while the C++ runs; InputError (bad scene,
// key or value) becomes ValueError with the same message the command line prints.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/camera_model.h"
#include "core/error.h"
#include "core/eye_coordinates.h"
#include "perception/ball_detector.h"
#include "render/eye_camera.h"
#include "render/eye_renderer.h"
#include "scenes/ball_flight.h"
#include "scenes/humanoid.h"
#include "scenes/scene_loader.h"
#include "sim/batch.h"
#include "sim/closed_loop.h"
#include "sim/dataset.h"
#include "sim/stage_options.h"
#include "sim/sweep.h"
#include "sim/trial_writer.h"
#include "timeline_arrays.h"

namespace py = pybind11;
using eyecatch::scenes::Scene;
using eyecatch::sim::ClosedLoop;
using eyecatch::sim::TrialResult;

namespace {

// A scene file, or the built-in default, with `--set`-style overrides (key, YAML text).
Scene LoadScene(const std::optional<std::string>& path, const std::vector<std::pair<std::string, std::string>>& set) {
  std::vector<eyecatch::scenes::Override> overrides;
  for (const auto& [key, value] : set) overrides.push_back({key, value});
  py::gil_scoped_release release;
  return path ? eyecatch::scenes::LoadSceneFile(*path, overrides) : eyecatch::scenes::DefaultScene(overrides);
}

// An eye frame as a new (H, W, 3) uint8 array, sRGB as in the PNGs.
py::array_t<std::uint8_t> ToArray(const eyecatch::ImageRgb8& rgb) {
  if (rgb.empty()) throw std::runtime_error("no eye frame yet: call step() first");
  py::array_t<std::uint8_t> a({rgb.height(), rgb.width(), rgb.channels()});
  std::copy(rgb.data(), rgb.data() + rgb.size(), a.mutable_data());
  return a;
}
py::array_t<std::uint8_t> EyeFrame(const ClosedLoop& loop) { return ToArray(loop.eye_frame().rgb); }
// Two eyes: the other eye's frame of the same tick.
py::array_t<std::uint8_t> OtherEyeFrame(const ClosedLoop& loop) {
  if (!loop.other_eye_frame()) throw std::runtime_error("one eye: the scene's eye.binocular is false");
  return ToArray(loop.other_eye_frame()->rgb);
}

// The eye camera: the scene's (render::MakeEyeCamera, the loop's), or one from its description (the
// text of a frame's eyecatch:camera metadata, "pinhole width=64 height=64 hfov_rad=1").
std::unique_ptr<eyecatch::CameraModel> CameraFor(const Scene& scene, const std::optional<std::string>& camera) {
  if (!camera) return eyecatch::render::MakeEyeCamera(scene.eye);
  return eyecatch::MakeCamera(eyecatch::CameraDescription::Parse(*camera));
}

Eigen::Isometry3d Pose(const Eigen::Matrix4d& X) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.matrix() = X;
  return out;
}

template <typename T>
py::array_t<T> ToArray(const eyecatch::Image<T>& image) {
  std::vector<py::ssize_t> shape = {image.height(), image.width()};
  if (image.channels() > 1) shape.push_back(image.channels());
  py::array_t<T> a(shape);
  std::copy(image.data(), image.data() + image.size(), a.mutable_data());
  return a;
}

// One eye frame as `eyecatch render` makes it: the body in its rest posture (the eye view does not
// draw the head, the only link a gaze would move), the eye at X_WE, and over the exposure
// ([t - exposure_s, t], eye.exposure_steps keyframes) the ball along its flight, or standing at
// `ball` when given; the eye stands still, or turns from X_WE_open (a saccade's blur). Returns rgb, or (rgb, depth, ids) with aovs.
py::object Render(const Scene& scene, const Eigen::Matrix4d& X_WE, const std::optional<Eigen::Matrix4d>& X_WE_open, double t_s, const std::optional<Eigen::Vector3d>& ball,
                  std::optional<bool> ball_visible, const std::optional<std::string>& camera_text,
                  std::optional<int> samples, std::optional<double> exposure_s, std::uint64_t frame, bool aovs,
                  bool sensor_noise) {
  eyecatch::render::Frame out;
  {
    py::gil_scoped_release release;
    const std::unique_ptr<eyecatch::CameraModel> camera = CameraFor(scene, camera_text);
    if (samples && *samples < 1) throw eyecatch::InputError("argument samples", "", "must be at least 1");
    const double exposure = exposure_s.value_or(scene.eye.exposure_s);
    if (!(exposure >= 0.0)) throw eyecatch::InputError("argument exposure_s", "", "must be >= 0");
    const double horizon = scene.duration_s + 1.0;
    if (!ball && !(t_s >= 0.0 && t_s <= horizon)) {
      throw eyecatch::InputError("argument t_s", "", "must be in [0, duration_s + 1] = [0, " + std::to_string(horizon) + "]");
    }
    const eyecatch::scenes::Humanoid humanoid(scene.character);
    const eyecatch::scenes::BallFlight flight(scene.ball, horizon);
    const auto X_WL = humanoid.ForwardKinematics(humanoid.rest()).X_WL;
    bool visible = true;
    for (const auto& iv : scene.perception.occlusions) visible = visible && !iv.Contains(t_s);
    visible = ball_visible.value_or(visible);
    auto state_at = [&](double ti) {
      eyecatch::render::SceneState s;
      s.p_WBall = ball ? *ball : flight.PositionAt(ti);  // before the release too, as the loop
      s.ball_visible = visible;
      s.X_WL = X_WL;
      return s;
    };
    const Eigen::Isometry3d pose = Pose(X_WE);
    eyecatch::render::Exposure e = eyecatch::render::Exposure::Still(pose, state_at(t_s));
    if (exposure > 0.0) {
      // The eye turns at constant speed (slerp) from X_WE_open to X_WE, its position linear between them.
      const Eigen::Isometry3d open = X_WE_open ? Pose(*X_WE_open) : pose;
      const Eigen::Quaterniond q_open(open.linear()), q_close(pose.linear());
      auto eye_at = [&](double f) {
        Eigen::Isometry3d X = pose;
        X.linear() = q_open.slerp(f, q_close).toRotationMatrix();
        X.translation() = (1.0 - f) * open.translation() + f * pose.translation();
        return X;
      };
      const int steps = scene.eye.exposure_steps;
      e.X_WC_open = open;
      e.open = state_at(t_s - exposure);
      for (int k = 1; k + 1 < steps; ++k) {
        const double f = static_cast<double>(k) / (steps - 1);
        e.X_WC_inner.push_back(X_WE_open ? eye_at(f) : pose);
        e.inner.push_back(state_at(t_s - exposure * (1.0 - f)));
      }
    } else if (X_WE_open) {
      throw eyecatch::InputError("argument X_WE_open", "", "needs an exposure (exposure_s > 0)");
    }
    eyecatch::render::Renderer renderer(scene, humanoid);
    eyecatch::render::FrameRequest request = eyecatch::render::EyeFrameRequest(scene.eye, frame);
    request.samples_per_pixel = samples.value_or(scene.eye.samples_per_pixel);
    request.aovs = aovs;
    request.sensor_noise = sensor_noise;
    out = renderer.Render(*camera, e, request);
  }
  py::array_t<std::uint8_t> rgb = ToArray(out.rgb);
  if (!aovs) return rgb;
  return py::make_tuple(rgb, ToArray(out.depth), ToArray(out.ids));
}

py::array_t<double> Vec(const Eigen::VectorXd& v) {
  py::array_t<double> a(v.size());
  std::copy(v.data(), v.data() + v.size(), a.mutable_data());
  return a;
}

py::array_t<double> Mat3(const Eigen::Matrix3d& m) {
  py::array_t<double> a({3, 3});
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) a.mutable_at(r, c) = m(r, c);
  return a;
}

// Perception on one frame, as the loop configures it (sim::DetectorOptionsFor) but without a gate.
py::dict Detect(const Scene& scene, const py::array& image, const Eigen::Matrix4d& X_WE, double t_s,
                std::uint64_t frame, const std::optional<std::string>& camera_text, double exposure_s,
                const std::optional<Eigen::Matrix4d>& X_WE_open) {
  const std::unique_ptr<eyecatch::CameraModel> camera = [&] {
    py::gil_scoped_release release;
    return CameraFor(scene, camera_text);
  }();
  if (!py::isinstance<py::array_t<std::uint8_t>>(image) || image.ndim() != 3 || image.shape(2) != 3) {
    std::string shape;
    for (py::ssize_t i = 0; i < image.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(image.shape(i));
    throw py::value_error("argument image: expected a uint8 array of shape (H, W, 3), got " +
                          std::string(py::str(image.dtype())) + " of shape (" + shape + ")");
  }
  if (image.shape(0) != camera->height() || image.shape(1) != camera->width()) {
    throw py::value_error("argument image: the image is " + std::to_string(image.shape(1)) + "x" +
                          std::to_string(image.shape(0)) + " but the camera model is " +
                          std::to_string(camera->width()) + "x" + std::to_string(camera->height()));
  }
  if (!(exposure_s >= 0.0)) throw py::value_error("argument exposure_s: must be >= 0");
  // A C-contiguous copy only when the array is not one already.
  const auto pixels = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(image);
  eyecatch::perception::Detection d;
  const eyecatch::perception::DetectorOptions options = eyecatch::sim::DetectorOptionsFor(scene);
  {
    py::gil_scoped_release release;
    const eyecatch::perception::BallDetector detector(*camera, options);
    eyecatch::perception::FrameInfo info(Pose(X_WE), t_s, frame);
    if (exposure_s > 0.0) {
      info.exposure_s = exposure_s;
      if (X_WE_open) info.X_WE_open = Pose(*X_WE_open);
    }
    const eyecatch::ImageView<const std::uint8_t> view(pixels.data(), camera->width(), camera->height(), 3,
                                                       std::ptrdiff_t{camera->width()} * 3);
    d = detector.Detect(view, info, std::nullopt);
  }
  py::dict out;
  out["measured"] = d.measurement.has_value();
  out["reason"] = std::string(eyecatch::perception::ReasonName(d.reason));
  out["blobs"] = d.blobs;
  out["area_px"] = d.area_px;
  out["centre_px"] = Vec(d.centre_px);
  out["radius_px"] = d.radius_px;
  if (d.measurement) {
    const eyecatch::BallMeasurement& m = *d.measurement;
    const Eigen::Vector3d p_E = eyecatch::PointFromEyeSpherical(m.z);
    out["t_s"] = m.t_s;
    out["z"] = Vec(m.z);
    out["R"] = Mat3(m.R);
    out["X_WE"] = py::array_t<double>({4, 4}, Eigen::Matrix4d(m.X_WE.matrix().transpose()).data());
    out["p_E"] = Vec(p_E);
    out["p_W"] = Vec(m.X_WE * p_E);
  } else {
    for (const char* k : {"t_s", "z", "R", "X_WE", "p_E", "p_W"}) out[k] = py::none();
  }
  // The swept cap's streak (with perception.retinal_motion, which fits it; as detect's JSON).
  out["streak"] = py::none();
  if (d.measurement && d.streak && options.streak_fit) {
    py::dict streak;
    streak["d_azel_rad"] = Vec(d.streak->d_azel);
    py::array_t<double> cov({2, 2});
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) cov.mutable_at(r, c) = d.streak->cov(r, c);
    streak["cov_rad2"] = cov;
    streak["length_rad"] = d.streak->length_rad;
    streak["resolved"] = d.streak->resolved;
    out["streak"] = streak;
  }
  return out;
}

int Jobs(std::optional<int> jobs) {
  if (jobs && (*jobs < 1 || *jobs > 1024)) throw py::value_error("argument jobs: must be in [1, 1024]");
  return jobs.value_or(static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
}

void CheckTrials(int trials) {
  if (trials < 1) throw py::value_error("argument trials: must be at least 1");
}

// As `eyecatch batch` (without its plots and progress).
void Batch(const Scene& scene, int trials, const std::string& out, std::optional<int> jobs,
           const std::optional<std::string>& shard, bool frames) {
  CheckTrials(trials);
  eyecatch::sim::BatchOptions o;
  o.out_dir = out;
  o.trials = trials;
  o.jobs = Jobs(jobs);
  if (shard) o.shard = eyecatch::sim::Shard::Parse(*shard, "argument shard");
  o.eye_frames = frames;
  py::gil_scoped_release release;
  eyecatch::sim::RunBatch(scene, o);
}

// As `eyecatch sweep`: `axes` (key, [YAML values]) over a base scene, loaded for each setting with the
// fixed overrides and then the setting's: from the scene file `path` (or the built-in default), as the
// command line does, or, given `scene`, from its YAML (scenes::ToYaml, which loads back to it).
void Sweep(const std::optional<Scene>& scene, const std::optional<std::string>& path,
           const std::vector<std::pair<std::string, std::vector<std::string>>>& axes,
           const std::vector<std::pair<std::string, std::string>>& fixed, int trials, const std::string& out,
           std::optional<int> jobs) {
  CheckTrials(trials);
  eyecatch::sim::SweepOptions o;
  o.out_dir = out;
  o.trials = trials;
  o.jobs = Jobs(jobs);
  for (const auto& [key, values] : axes) o.axes.push_back({key, values});
  py::gil_scoped_release release;
  const std::string yaml = scene ? eyecatch::scenes::ToYaml(*scene) : "";
  eyecatch::sim::RunSweep(
      [&](const std::vector<eyecatch::scenes::Override>& setting) {
        std::vector<eyecatch::scenes::Override> overrides;
        for (const auto& [key, value] : fixed) overrides.push_back({key, value});
        overrides.insert(overrides.end(), setting.begin(), setting.end());
        if (scene) return eyecatch::scenes::LoadSceneText(yaml, scene->source, overrides);
        return path ? eyecatch::scenes::LoadSceneFile(*path, overrides) : eyecatch::scenes::DefaultScene(overrides);
      },
      o);
}

// As `eyecatch dataset`.
void Dataset(const Scene& scene, int trials, const std::string& out, std::optional<int> jobs, int every, bool coco,
             const std::optional<std::string>& shard) {
  CheckTrials(trials);
  if (every < 1) throw py::value_error("argument every: must be at least 1");
  eyecatch::sim::DatasetOptions o;
  o.batch.out_dir = out;
  o.batch.trials = trials;
  o.batch.jobs = Jobs(jobs);
  if (shard) o.batch.shard = eyecatch::sim::Shard::Parse(*shard, "argument shard");
  o.every = every;
  o.coco = coco;
  py::gil_scoped_release release;
  eyecatch::sim::RunDataset(scene, o);
}

}  // namespace

PYBIND11_MODULE(_eyecatch, m) {
  m.doc() = "eyecatch: a person catching a thrown ball, with ray-traced vision in the loop";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const eyecatch::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<Scene>(m, "Scene", "A resolved scene (every key set); load_scene() makes one.")
      .def_readonly("name", &Scene::name)
      .def_readonly("seed", &Scene::seed)
      .def_readonly("duration_s", &Scene::duration_s)
      .def_readonly("source", &Scene::source)
      .def("to_yaml", &eyecatch::scenes::ToYaml, "the scene as YAML, every key (what a trial's scene.yaml holds)");
  m.def("_load_scene", &LoadScene, py::arg("path"), py::arg("set"));

  py::class_<TrialResult>(m, "TrialResult", "A trial's summary (trial.json)")
      .def_readonly("caught", &TrialResult::caught)
      .def_property_readonly("outcome", [](const TrialResult& r) { return eyecatch::ToString(r.outcome); })
      .def_property_readonly("outcome_reason", &eyecatch::sim::OutcomeReasonText)
      .def_readonly("catch_time_s", &TrialResult::catch_time_s)
      .def_readonly("contact_time_s", &TrialResult::contact_time_s)
      .def_readonly("decision_time_s", &TrialResult::decision_time_s)
      .def_readonly("position_rmse_m", &TrialResult::position_rmse_m)
      .def_readonly("frames", &TrialResult::frames)
      .def_readonly("embree_isa", &TrialResult::embree_isa)
      .def_property_readonly("saccades", [](const TrialResult& r) { return r.saccades.size(); })
      .def_property_readonly("ticks", [](const TrialResult& r) { return r.timeline.size(); })
      .def("_timeline", &TimelineArrays)
      .def("_json", [](const TrialResult& r) { return eyecatch::sim::TrialJson(r); });

  py::class_<ClosedLoop>(m, "ClosedLoop", "One closed-loop trial, tick by tick (sim/closed_loop.h)")
      .def(py::init<const Scene&>(), py::arg("scene"), py::call_guard<py::gil_scoped_release>())
      .def("step", &ClosedLoop::Step, py::call_guard<py::gil_scoped_release>(),
           "runs one tick (render, detect, estimate, plan, move, contact, log); False once the trial is over")
      .def_property_readonly("done", &ClosedLoop::done)
      .def_property_readonly("t_s", &ClosedLoop::t_s)
      .def("eye_frame", &EyeFrame, "the last tick's eye frame: uint8 (H, W, 3), the pixels of the CLI's PNG")
      .def("other_eye_frame", &OtherEyeFrame,
           "two eyes (eye.binocular): the other eye's frame of the last tick, as eye_left/ or eye_right/ holds it")
      .def("result", &ClosedLoop::Result, py::call_guard<py::gil_scoped_release>(),
           "the trial's summary so far (complete once step() returned False)");

  m.def("_render", &Render, py::arg("scene"), py::arg("X_WE"), py::arg("X_WE_open"), py::arg("t_s"), py::arg("ball"), py::arg("ball_visible"),
        py::arg("camera"), py::arg("samples"), py::arg("exposure_s"), py::arg("frame"), py::arg("aovs"),
        py::arg("sensor_noise"));
  m.def("_detect", &Detect, py::arg("scene"), py::arg("image"), py::arg("X_WE"), py::arg("t_s"), py::arg("frame"),
        py::arg("camera"), py::arg("exposure_s"), py::arg("X_WE_open"));
  m.def("_batch", &Batch, py::arg("scene"), py::arg("trials"), py::arg("out"), py::arg("jobs"), py::arg("shard"),
        py::arg("frames"));
  m.def("_sweep", &Sweep, py::arg("scene"), py::arg("path"), py::arg("axes"), py::arg("fixed"), py::arg("trials"), py::arg("out"), py::arg("jobs"));
  m.def("_dataset", &Dataset, py::arg("scene"), py::arg("trials"), py::arg("out"), py::arg("jobs"), py::arg("every"),
        py::arg("coco"), py::arg("shard"));
}
