// eyecatch._eyecatch: the C++ simulator for Python (pybind11). The package eyecatch (__init__.py)
// wraps it; see there for the API. The GIL is released while the C++ runs; InputError (bad scene,
// key or value) becomes ValueError with the same message the command line prints.

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstddef>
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
using eyecatch::sim::TickRecord;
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

// timeline.csv's columns, in its order: a number (float64, NaN where the CSV's cell is empty), a flag
// (bool, the CSV's 0/1) or a string (a list of str; the package makes it a numpy str array).
enum class Kind { kNumber, kFlag, kString };
struct Column {
  const char* name;
  Kind kind;
  double (*number)(const TickRecord&) = nullptr;
  bool (*flag)(const TickRecord&) = nullptr;
  const std::string& (*text)(const TickRecord&) = nullptr;
};

Column Num(const char* name, double (*f)(const TickRecord&)) { return {name, Kind::kNumber, f, nullptr, nullptr}; }
Column Flag(const char* name, bool (*f)(const TickRecord&)) { return {name, Kind::kFlag, nullptr, f, nullptr}; }
Column Text(const char* name, const std::string& (*f)(const TickRecord&)) {
  return {name, Kind::kString, nullptr, nullptr, f};
}

// Kept in step with sim::TimelineCsv (sim/trial_writer.cc); the Python test compares the two.
const std::vector<Column>& TimelineColumns() {
  static const std::vector<Column> columns = {
      Num("t_s", [](const TickRecord& t) { return t.t_s; }),
      Text("phase", [](const TickRecord& t) -> const std::string& { return t.phase; }),
      Text("hand_phase", [](const TickRecord& t) -> const std::string& { return t.hand_phase; }),
      Num("ball_x", [](const TickRecord& t) { return t.ball_W.x(); }),
      Num("ball_y", [](const TickRecord& t) { return t.ball_W.y(); }),
      Num("ball_z", [](const TickRecord& t) { return t.ball_W.z(); }),
      Num("est_x", [](const TickRecord& t) { return t.est_W.x(); }),
      Num("est_y", [](const TickRecord& t) { return t.est_W.y(); }),
      Num("est_z", [](const TickRecord& t) { return t.est_W.z(); }),
      Num("est_sigma_m", [](const TickRecord& t) { return t.est_sigma_m; }),
      Num("est_err_m", [](const TickRecord& t) { return t.est_error_m; }),
      Num("nees", [](const TickRecord& t) { return t.nees; }),
      Flag("meas", [](const TickRecord& t) { return t.meas; }),
      Text("meas_reason", [](const TickRecord& t) -> const std::string& { return t.meas_reason; }),
      Num("nis", [](const TickRecord& t) { return t.nis; }),
      Num("meas_t_s", [](const TickRecord& t) { return t.meas_t_s; }),
      Flag("ball_visible", [](const TickRecord& t) { return t.ball_visible; }),
      Num("ball_ecc_deg", [](const TickRecord& t) { return t.ball_ecc_deg; }),
      Num("ball_az_deg", [](const TickRecord& t) { return t.ball_az_deg; }),
      Num("ball_el_deg", [](const TickRecord& t) { return t.ball_el_deg; }),
      Num("blob_area_px", [](const TickRecord& t) { return t.blob_area_px; }),
      Num("blob_u", [](const TickRecord& t) { return t.blob_px.x(); }),
      Num("blob_v", [](const TickRecord& t) { return t.blob_px.y(); }),
      Num("gaze_az_deg", [](const TickRecord& t) { return t.gaze_az_deg; }),
      Num("gaze_el_deg", [](const TickRecord& t) { return t.gaze_el_deg; }),
      Num("head_qz_deg", [](const TickRecord& t) { return t.head_qz_deg; }),
      Num("head_qy_deg", [](const TickRecord& t) { return t.head_qy_deg; }),
      Num("hand_x", [](const TickRecord& t) { return t.hand_W.x(); }),
      Num("hand_y", [](const TickRecord& t) { return t.hand_W.y(); }),
      Num("hand_z", [](const TickRecord& t) { return t.hand_W.z(); }),
      Num("hand_target_x", [](const TickRecord& t) { return t.hand_target_W.x(); }),
      Num("hand_target_y", [](const TickRecord& t) { return t.hand_target_W.y(); }),
      Num("hand_target_z", [](const TickRecord& t) { return t.hand_target_W.z(); }),
      Num("hand_speed", [](const TickRecord& t) { return t.hand_speed_mps; }),
      Num("palm_ball_m", [](const TickRecord& t) { return t.palm_ball_m; }),
      Num("decision_sigma_m", [](const TickRecord& t) { return t.decision_sigma_m; }),
      Num("grasp", [](const TickRecord& t) { return t.grasp; }),
      Num("palm_nx", [](const TickRecord& t) { return t.palm_normal_W.x(); }),
      Num("palm_ny", [](const TickRecord& t) { return t.palm_normal_W.y(); }),
      Num("palm_nz", [](const TickRecord& t) { return t.palm_normal_W.z(); }),
  };
  return columns;
}

// The timeline as {column: array}, in timeline.csv's column order. The arrays are allocated with the
// GIL and filled without it; the string columns are lists (they need the GIL to build).
py::dict Timeline(const TrialResult& r) {
  const std::vector<TickRecord>& ticks = r.timeline;
  const auto n = static_cast<py::ssize_t>(ticks.size());
  const std::vector<Column>& columns = TimelineColumns();
  std::vector<py::array> arrays(columns.size());
  std::vector<void*> data(columns.size(), nullptr);
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c].kind == Kind::kNumber) {
      py::array_t<double> a(n);
      data[c] = a.mutable_data();
      arrays[c] = std::move(a);
    } else if (columns[c].kind == Kind::kFlag) {
      py::array_t<bool> a(n);
      data[c] = a.mutable_data();
      arrays[c] = std::move(a);
    }
  }
  {
    py::gil_scoped_release release;
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const Column& col = columns[c];
      if (col.kind == Kind::kNumber) {
        auto* out = static_cast<double*>(data[c]);
        for (py::ssize_t i = 0; i < n; ++i) out[i] = col.number(ticks[static_cast<std::size_t>(i)]);
      } else if (col.kind == Kind::kFlag) {
        auto* out = static_cast<bool*>(data[c]);
        for (py::ssize_t i = 0; i < n; ++i) out[i] = col.flag(ticks[static_cast<std::size_t>(i)]);
      }
    }
  }
  py::dict out;
  for (std::size_t c = 0; c < columns.size(); ++c) {
    const Column& col = columns[c];
    if (col.kind == Kind::kString) {
      py::list values(n);
      for (py::ssize_t i = 0; i < n; ++i) values[i] = py::str(col.text(ticks[static_cast<std::size_t>(i)]));
      out[col.name] = std::move(values);
    } else {
      out[col.name] = std::move(arrays[c]);
    }
  }
  return out;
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
      .def_property_readonly("ticks", [](const TrialResult& r) { return r.timeline.size(); })
      .def("_timeline", &Timeline)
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
