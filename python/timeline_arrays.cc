// See timeline_arrays.h.

#include "timeline_arrays.h"

#include <pybind11/numpy.h>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace py = pybind11;
using eyecatch::sim::TickRecord;

namespace {

// timeline.csv's columns, in its order: a number (float64, NaN where the CSV's cell is empty), a flag
// (bool, the CSV's 0/1) or a string (a list of str; the package makes it a numpy str array).
enum class Kind { kNumber, kFlag, kString };
struct Column {
  const char* name;
  Kind kind;
  double (*number)(const TickRecord&) = nullptr;
  bool (*flag)(const TickRecord&) = nullptr;
  std::string (*text)(const TickRecord&) = nullptr;
};

Column Num(const char* name, double (*f)(const TickRecord&)) { return {name, Kind::kNumber, f, nullptr, nullptr}; }
Column Flag(const char* name, bool (*f)(const TickRecord&)) { return {name, Kind::kFlag, nullptr, f, nullptr}; }
Column Text(const char* name, std::string (*f)(const TickRecord&)) {
  return {name, Kind::kString, nullptr, nullptr, f};
}

// Kept in step with sim::TimelineCsv (sim/trial_writer.cc); the Python test compares the two.
const std::vector<Column>& TimelineColumns() {
  static const std::vector<Column> columns = {
      Num("t_s", [](const TickRecord& t) { return t.t_s; }),
      Text("phase", [](const TickRecord& t) { return eyecatch::ToString(t.phase); }),
      Text("hand_phase", [](const TickRecord& t) { return eyecatch::ToString(t.hand_phase); }),
      Num("ball_x", [](const TickRecord& t) { return t.ball_W.x(); }),
      Num("ball_y", [](const TickRecord& t) { return t.ball_W.y(); }),
      Num("ball_z", [](const TickRecord& t) { return t.ball_W.z(); }),
      Num("est_x", [](const TickRecord& t) { return t.est_W.x(); }),
      Num("est_y", [](const TickRecord& t) { return t.est_W.y(); }),
      Num("est_z", [](const TickRecord& t) { return t.est_W.z(); }),
      Num("est_sigma_m", [](const TickRecord& t) { return t.est_sigma_m; }),
      Num("est_err_m", [](const TickRecord& t) { return t.est_error_m; }),
      Num("est_vel_err_mps", [](const TickRecord& t) { return t.est_velocity_error_mps; }),
      Num("nees", [](const TickRecord& t) { return t.nees; }),
      Flag("meas", [](const TickRecord& t) { return t.meas; }),
      Text("meas_reason", [](const TickRecord& t) { return eyecatch::ToString(t.meas_reason); }),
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

}  // namespace

py::dict TimelineArrays(const eyecatch::sim::TrialResult& r) {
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


