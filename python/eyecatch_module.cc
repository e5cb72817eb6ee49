// eyecatch._eyecatch: the C++ simulator for Python (pybind11). The package eyecatch (__init__.py)
// wraps it; see there for the API. The GIL is released while the C++ runs; InputError (bad scene,
// key or value) becomes ValueError with the same message the command line prints.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/error.h"
#include "scenes/scene_loader.h"
#include "sim/closed_loop.h"
#include "sim/trial_writer.h"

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

// The last eye frame as a new (H, W, 3) uint8 array, sRGB as in the PNGs.
py::array_t<std::uint8_t> EyeFrame(const ClosedLoop& loop) {
  const eyecatch::ImageRgb8& rgb = loop.eye_frame().rgb;
  if (rgb.empty()) throw std::runtime_error("no eye frame yet: call step() first");
  py::array_t<std::uint8_t> a({rgb.height(), rgb.width(), rgb.channels()});
  std::copy(rgb.data(), rgb.data() + rgb.size(), a.mutable_data());
  return a;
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
      .def_readonly("outcome", &TrialResult::outcome)
      .def_readonly("outcome_reason", &TrialResult::outcome_reason)
      .def_readonly("catch_time_s", &TrialResult::catch_time_s)
      .def_readonly("contact_time_s", &TrialResult::contact_time_s)
      .def_readonly("decision_time_s", &TrialResult::decision_time_s)
      .def_readonly("position_rmse_m", &TrialResult::position_rmse_m)
      .def_readonly("frames", &TrialResult::frames)
      .def_readonly("embree_isa", &TrialResult::embree_isa)
      .def_property_readonly("saccades", [](const TrialResult& r) { return r.saccades.size(); })
      .def("_json", [](const TrialResult& r) { return eyecatch::sim::TrialJson(r); });

  py::class_<ClosedLoop>(m, "ClosedLoop", "One closed-loop trial, tick by tick (sim/closed_loop.h)")
      .def(py::init<const Scene&>(), py::arg("scene"), py::call_guard<py::gil_scoped_release>())
      .def("step", &ClosedLoop::Step, py::call_guard<py::gil_scoped_release>(),
           "runs one tick (render, detect, estimate, plan, move, contact, log); False once the trial is over")
      .def_property_readonly("done", &ClosedLoop::done)
      .def_property_readonly("t_s", &ClosedLoop::t_s)
      .def("eye_frame", &EyeFrame, "the last tick's eye frame: uint8 (H, W, 3), the pixels of the CLI's PNG")
      .def("result", &ClosedLoop::Result, py::call_guard<py::gil_scoped_release>(),
           "the trial's summary so far (complete once step() returned False)");
}
