#include "sim/human_comparison.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "core/median.h"
#include "scenes/scene_loader.h"
#include "sim/batch.h"
#include "sim/read_file.h"

namespace eyecatch::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kNear = "ball.launch.position=[5.25,0.2,1.4]";  // launches 3.5-7 m away
constexpr const char* kNearVary = "{launch_offset_m: [1.75, 0.6, 0.15], target_offset_m: [0.1, 0.15, 0.15]}";
constexpr const char* kNaturalVary =
    "{launch_offset_m: [1.75, 0.6, 0.15], target_offset_m: [0.1, 0.15, 0.15], flight_time_s: [0.8, 1.5]}";
constexpr const char* kFarVary = "{launch_offset_m: [0.3, 0.5, 0.1], target_offset_m: [0.1, 0.15, 0.15]}";

// The trials of one experiment, as their trial.json.
using Trials = std::vector<json>;

Trials ReadTrials(const fs::path& dir) {
  Trials t;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir / "trials")) {
    if (e.is_directory() && e.path().filename().string()[0] != '.') files.push_back(e.path() / "trial.json");
  }
  std::sort(files.begin(), files.end());
  for (const auto& f : files) t.push_back(json::parse(ReadFileText(f.string())));
  return t;
}

double Number(const json& j, const char* a, const char* b = nullptr) {
  const json* p = &j;
  for (const char* k : {a, b}) {
    if (!k) break;
    if (!p->is_object() || !p->contains(k)) return NAN;
    p = &(*p)[k];
  }
  return p->is_number() ? p->get<double>() : NAN;
}

double CatchRate(const Trials& t) {
  const auto n = std::count_if(t.begin(), t.end(), [](const json& j) { return j.value("caught", false); });
  return t.empty() ? NAN : static_cast<double>(n) / t.size();
}

std::vector<double> Observer(const Trials& t, const char* key) {
  std::vector<double> v;
  for (const auto& j : t) v.push_back(Number(j, "observer", key));
  return v;
}

std::string Format(const char* fmt, double a, double b = NAN, double c = NAN, double d = NAN) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}

std::string Percent(double x) { return Format("%.0f%%", 100 * x); }

}  // namespace

std::vector<HumanExperiment> HumanExperiments() {
  return {
      {"natural", {kNear}, kNaturalVary, 40},
      {"whole_flight", {kNear}, kNearVary, 12},
      {"end_hidden", {kNear, "perception.occlusions=[[0.9,2.5]]"}, kNearVary, 12},
      {"end_only", {kNear, "perception.occlusions=[[0,0.9]]"}, kNearVary, 12},
      {"blank", {kNear, "perception.occlusions=[[0.3,0.8]]"}, kNearVary, 12},
      {"far_1.0", {"ball.launch.position=[8,0.2,1.4]", "ball.launch.flight_time_s=1.0"}, kFarVary, 10},
      {"far_0.75", {"ball.launch.position=[8,0.2,1.4]", "ball.launch.flight_time_s=0.75"}, kFarVary, 10},
      {"far_0.5", {"ball.launch.position=[8,0.2,1.4]", "ball.launch.flight_time_s=0.5"}, kFarVary, 10},
  };
}

std::string BatchCommand(const HumanExperiment& e, const std::string& out_dir) {
  std::string c = "eyecatch batch scenes/default.yaml";
  for (const auto& s : e.sets) c += " --set '" + s + "'";
  c += " --vary '" + e.vary + "' --trials " + std::to_string(e.trials) + " --out " + out_dir + "/" + e.id;
  return c;
}

namespace {

using Results = std::map<std::string, Trials>;
using Findings = std::vector<HumanFinding>;

// Every experiment run as a batch under o.out_dir/<id>, its trials read back.
Results RunExperiments(const std::vector<HumanExperiment>& experiments, const HumanComparisonOptions& o) {
  int total = 0, done_before = 0;
  for (const auto& e : experiments) total += e.trials;
  Results r;
  for (const auto& e : experiments) {
    std::vector<scenes::Override> overrides;
    for (const auto& s : e.sets) overrides.push_back(scenes::ParseOverride(s));
    overrides.push_back({"vary", e.vary});
    BatchOptions b;
    b.out_dir = (fs::path(o.out_dir) / e.id).string();
    b.trials = e.trials;
    b.jobs = o.jobs;
    if (o.progress) b.progress = [&](int done, int) { o.progress(done_before + done, total); };
    RunBatch(scenes::DefaultScene(overrides), b);
    done_before += e.trials;
    r[e.id] = ReadTrials(b.out_dir);
  }
  return r;
}

// The natural tosses: how often and when the hand catches.
void CatchingFindings(const Trials& natural, Findings* f) {
  const double rate = CatchRate(natural);
  f->push_back({"gentle underhand tosses: about 95% caught", "Pan & Niemeyer 2017",
                Percent(rate) + " of " + std::to_string(natural.size()) + " caught", ">= 95%", "natural", rate >= 0.95});
  std::vector<double> lag;
  int near = 0;
  for (const auto& j : natural) {
    const double d = Number(j, "decision_time_s") - Number(j, "apex_time_s");
    lag.push_back(d);
    near += std::abs(d) <= 0.15;
  }
  const double share = static_cast<double>(near) / natural.size();
  f->push_back({"the final movement starts near the apex (89 ms after it in self-tosses)",
                "Amazeen et al. 2001; Yeo et al. 2012",
                Percent(share) + " within 150 ms of the apex, median " + Format("%+.0f ms", 1e3 * Median(lag)),
                ">= 80% within 150 ms", "natural", share >= 0.8});
}

// The natural tosses: the observer's delay and its eye movements.
void EyeFindings(const Trials& natural, Findings* f) {
  const double delay = Median(Observer(natural, "visual_delay_s"));
  f->push_back({"visual delay, image to on-line correction: about 100 ms (80-120)", "Brenner & Smeets 1997",
                Format("median %.0f ms", 1e3 * delay), ">= 80 ms", "natural", delay >= 0.08 - 1e-9});
  const double first = Median(Observer(natural, "first_saccade_s"));
  f->push_back({"saccade latency 100-300 ms, mean about 200 ms", "Carpenter, Movements of the Eyes",
                Format("first saccade: median %.0f ms after release", 1e3 * first), "median in 100-300 ms", "natural",
                first >= 0.1 && first <= 0.3});
  double frames = 0, used = 0;
  for (const auto& j : natural) frames += Number(j, "observer", "saccade_frames"), used += Number(j, "observer", "saccade_frames_used");
  const double share = frames > 0 ? used / frames : NAN;
  f->push_back({"saccadic suppression: vision is suppressed from ~50 ms before a saccade to ~50 ms after",
                "Burr, Morrone & Ross 1994", Percent(share) + " of " + Format("%.0f", frames) + " frames taken in saccades used",
                "<= 25%", "natural", share <= 0.25});
  const double gain = Median(Observer(natural, "pursuit_gain"));
  f->push_back({"smooth pursuit gain below 1, 0.8-0.95 typical", "Lisberger 1987; de Brouwer et al. 2002",
                Format("median %.2f", gain), "in 0.8-0.95", "natural", gain >= 0.8 && gain <= 0.95});
  const double with = Median(Observer(natural, "saccades_with_hand_onset"));
  f->push_back({"saccades start with the hand's submovements", "Yeo et al. 2012",
                Format("median share of saccades with a hand onset within 20 ms: %.2f", with), ">= 0.9", "natural",
                with >= 0.9});
}

// Parts of the flight hidden: the end, all but the end, a blank in the middle.
void OcclusionFindings(const Results& r, Findings* f) {
  const double whole = CatchRate(r.at("whole_flight")), hidden = CatchRate(r.at("end_hidden"));
  f->push_back({"hiding the last ~200 ms before the catch costs little", "Sharp & Whiting 1974; Lopez-Moliner & Brenner 2016",
                Percent(hidden) + " caught, against " + Percent(whole) + " seeing the whole flight",
                "at most 15 points lower", "end_hidden, whole_flight", hidden >= whole - 0.15 - 1e-9});
  const double only = CatchRate(r.at("end_only"));
  f->push_back({"seeing only the last ~200 ms fails", "Sharp & Whiting 1974; Lopez-Moliner & Brenner 2016",
                Percent(only) + " caught", "<= 25%", "end_only", only <= 0.25});
  const double gaze = Median(Observer(r.at("blank"), "gaze_error_after_blank_deg"));
  f->push_back({"during a 500 ms blank the gaze moves on with the ball: within ~4 deg when it reappears",
                "Binaee & Diaz 2019", Format("median %.1f deg", gaze), "<= 5 deg", "blank", gaze <= 5.0});
}

// Throws from 8 m with shorter and shorter flights.
void FarFindings(const Results& r, Findings* f) {
  const double slow = CatchRate(r.at("far_1.0")), mid = CatchRate(r.at("far_0.75")), fast = CatchRate(r.at("far_0.5"));
  f->push_back({"from about 8 m, success falls as the flight shortens (faster balls); long flights are easy",
                "Mazyn et al. 2007; Tijtgat et al. 2010",
                Percent(slow) + " caught at 1.0 s, " + Percent(mid) + " at 0.75 s, " + Percent(fast) + " at 0.5 s",
                ">= 90% at 1.0 s; falling; 0.5 s at least 30 points below", "far_*",
                slow >= 0.9 && mid <= slow && fast <= mid && fast <= slow - 0.3 + 1e-9});
}

}  // namespace

std::vector<HumanFinding> CompareWithHumans(const HumanComparisonOptions& o) {
  const Results r = RunExperiments(HumanExperiments(), o);
  Findings f;
  CatchingFindings(r.at("natural"), &f);
  EyeFindings(r.at("natural"), &f);
  OcclusionFindings(r, &f);
  FarFindings(r, &f);
  return f;
}

std::string HumanComparisonMarkdown(const std::vector<HumanFinding>& findings) {
  std::string out = "| people | source | simulated | test | experiments | holds |\n|---|---|---|---|---|---|\n";
  for (const auto& f : findings) {
    out += "| " + f.human + " | " + f.source + " | " + f.simulated + " | " + f.test + " | " + f.experiments + " | " +
           (f.holds ? "yes" : "**no**") + " |\n";
  }
  return out;
}

}  // namespace eyecatch::sim
