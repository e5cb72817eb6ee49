#include "sim/internal/batch_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace eyecatch::sim {

using nlohmann::ordered_json;

Proportion WilsonInterval(int k, int n, double z) {
  Proportion r{k, n, 0, 0, 0};
  if (n == 0) return r;
  r.p = static_cast<double>(k) / n;
  const double z2 = z * z, denom = 1 + z2 / n;
  const double centre = (r.p + z2 / (2 * n)) / denom;
  const double half = z * std::sqrt(r.p * (1 - r.p) / n + z2 / (4.0 * n * n)) / denom;
  r.lo = std::max(0.0, centre - half);
  r.hi = std::min(1.0, centre + half);
  return r;
}

namespace {

double Get(const ordered_json& j, std::initializer_list<const char*> path) {
  const ordered_json* p = &j;
  for (const char* k : path) {
    if (!p->is_object() || !p->contains(k)) return NAN;
    p = &(*p)[k];
  }
  return p->is_number() ? p->get<double>() : NAN;
}

std::string Fmt(double x) {
  if (!std::isfinite(x)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

std::string Quantiles(std::vector<double> v, int digits) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return "| - | - | - | - | - | 0 |";
  std::sort(v.begin(), v.end());
  auto q = [&](double f) { return v[static_cast<std::size_t>(std::lround(f * (v.size() - 1)))]; };
  char buf[200];
  std::snprintf(buf, sizeof buf, "| %.*f | %.*f | %.*f | %.*f | %.*f | %zu |", digits, v.front(), digits, q(0.1), digits,
                q(0.5), digits, q(0.9), digits, v.back(), v.size());
  return buf;
}

}  // namespace

ordered_json BatchRow(const ordered_json& trial, int index) {
  ordered_json row = {{"index", index}};
  for (const char* k : {"seed", "outcome", "outcome_reason", "caught", "catch_time_s", "apex_time_s", "decision_time_s",
                        "frames", "closest_palm_ball_m", "estimator", "observer"}) {
    if (trial.contains(k)) row[k] = trial[k];
  }
  if (trial.contains("saccades")) row["saccade_count"] = trial["saccades"].size();
  if (trial.contains("throw")) {
    for (const char* k : {"flight_time_s", "launch_position", "ball_radius_m", "sun_intensity"}) {
      if (trial["throw"].contains(k)) row["throw"][k] = trial["throw"][k];
    }
  }
  return row;
}

std::string SummaryCsv(const std::vector<ordered_json>& trials) {
  std::string out =
      "trial,seed,outcome,outcome_reason,caught,catch_time_s,apex_time_s,decision_time_s,decision_minus_apex_s,"
      "saccades,position_rmse_m,nees_mean,measurements,frames,closest_palm_ball_m,flight_time_s,launch_x,launch_y,"
      "launch_z,ball_radius_m,sun_intensity,first_saccade_s,visual_delay_s,saccade_frames,saccade_frames_used,"
      "pursuit_gain,saccades_with_hand_onset,gaze_error_after_blank_deg\n";
  for (const auto& t : trials) {
    const double decision = Get(t, {"decision_time_s"}), apex = Get(t, {"apex_time_s"});
    std::vector<std::string> c = {
        std::to_string(t.at("index").get<int>()),
        std::to_string(t.at("seed").get<std::uint64_t>()),
        t.value("outcome", ""),
        t.value("outcome_reason", ""),
        t.value("caught", false) ? "1" : "0",
        Fmt(Get(t, {"catch_time_s"})),
        Fmt(apex),
        Fmt(decision),
        Fmt(decision - apex),
        std::to_string(t.value("saccade_count", 0)),
        Fmt(Get(t, {"estimator", "position_rmse_m"})),
        Fmt(Get(t, {"estimator", "nees_mean"})),
        Fmt(Get(t, {"estimator", "measurements"})),
        Fmt(Get(t, {"frames"})),
        Fmt(Get(t, {"closest_palm_ball_m"})),
        Fmt(Get(t, {"throw", "flight_time_s"})),
    };
    for (int k = 0; k < 3; ++k) {
      const auto& p = t.contains("throw") ? t["throw"]["launch_position"] : ordered_json();
      c.push_back(p.is_array() && p[k].is_number() ? Fmt(p[k].get<double>()) : "");
    }
    c.push_back(Fmt(Get(t, {"throw", "ball_radius_m"})));
    c.push_back(Fmt(Get(t, {"throw", "sun_intensity"})));
    for (const char* k : {"first_saccade_s", "visual_delay_s", "saccade_frames", "saccade_frames_used", "pursuit_gain",
                          "saccades_with_hand_onset", "gaze_error_after_blank_deg"}) {
      c.push_back(Fmt(Get(t, {"observer", k})));
    }
    for (std::size_t i = 0; i < c.size(); ++i) out += (i ? "," : "") + c[i];
    out += "\n";
  }
  return out;
}

std::string ReportMarkdown(const ordered_json& identity, const std::vector<ordered_json>& trials) {
  int caught = 0;
  std::map<std::string, int> outcomes;
  std::vector<double> rmse, catch_time, decision_apex, saccades, first_saccade, delay, gain;
  int saccade_frames = 0, saccade_frames_used = 0;
  for (const auto& t : trials) {
    caught += t.value("caught", false) ? 1 : 0;
    const std::string reason = t.value("outcome_reason", "");
    ++outcomes[t.value("outcome", "?") + (reason.empty() ? "" : " (" + reason + ")")];
    rmse.push_back(Get(t, {"estimator", "position_rmse_m"}));
    catch_time.push_back(Get(t, {"catch_time_s"}));
    decision_apex.push_back(Get(t, {"decision_time_s"}) - Get(t, {"apex_time_s"}));
    saccades.push_back(Get(t, {"saccade_count"}));
    first_saccade.push_back(Get(t, {"observer", "first_saccade_s"}));
    delay.push_back(Get(t, {"observer", "visual_delay_s"}));
    gain.push_back(Get(t, {"observer", "pursuit_gain"}));
    const double frames = Get(t, {"observer", "saccade_frames"}), used = Get(t, {"observer", "saccade_frames_used"});
    if (std::isfinite(frames) && std::isfinite(used)) saccade_frames += frames, saccade_frames_used += used;
  }
  const Proportion p = WilsonInterval(caught, static_cast<int>(trials.size()));
  char line[256];
  std::string out = "# Batch report: " + identity.value("scene", "") + "\n\n";
  std::snprintf(line, sizeof line, "%zu of %d trials finished (shard %s).\n\n", trials.size(),
                identity.value("trials", 0), identity.value("shard", "0/1").c_str());
  out += line;
  std::snprintf(line, sizeof line, "**Catch rate: %d / %d = %.1f%%** (95%% Wilson interval %.1f%% to %.1f%%).\n\n", p.k,
                p.n, 100 * p.p, 100 * p.lo, 100 * p.hi);
  out += line;
  out += "| outcome | trials |\n|---|---|\n";
  for (const auto& [k, v] : outcomes) out += "| " + k + " | " + std::to_string(v) + " |\n";
  out += "\n| quantity | min | 10% | median | 90% | max | n |\n|---|---|---|---|---|---|---|\n";
  out += "| position RMSE (m) " + Quantiles(rmse, 4) + "\n";
  out += "| catch time (s) " + Quantiles(catch_time, 3) + "\n";
  out += "| decision - apex (s) " + Quantiles(decision_apex, 3) + "\n";
  out += "| saccades per trial " + Quantiles(saccades, 0) + "\n";
  out += "| first saccade onset (s) " + Quantiles(first_saccade, 3) + "\n";
  out += "| visual delay (s) " + Quantiles(delay, 3) + "\n";
  out += "| pursuit gain " + Quantiles(gain, 2) + "\n";
  std::snprintf(line, sizeof line, "\nFrames taken during saccades with the ball in view: %d, measurements used from them: %d.\n",
                saccade_frames, saccade_frames_used);
  out += line;
  return out;
}

}  // namespace eyecatch::sim
