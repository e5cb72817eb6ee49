#include "sim/sweep.h"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/median.h"
#include "core/error.h"
#include "sim/atomic_file.h"
#include "sim/batch.h"
#include "sim/internal/batch_report.h"
#include "sim/read_file.h"

namespace eyecatch::sim {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

SweepAxis ParseSweepAxis(const std::string& argument) {
  const scenes::Override o = scenes::ParseOverride(argument);
  SweepAxis axis{o.key, {}};
  int depth = 0;
  char quote = 0;
  std::string current;
  for (char c : o.value) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == ',' && depth == 0) {
      axis.values.push_back(current);
      current.clear();
      continue;
    }
    current += c;
  }
  axis.values.push_back(current);
  for (const auto& v : axis.values) {
    if (v.find_first_not_of(" \t") == std::string::npos) {
      throw InputError("--set " + argument, o.key, "an empty value in the list");
    }
  }
  return axis;
}

namespace {

struct SettingStats {
  std::vector<int> caught;      // per trial (index order)
  std::vector<double> rmse;
  std::vector<double> decision_minus_apex;
  std::vector<double> range_rmse;  // perception's range over the flight
};

SettingStats Collect(const fs::path& batch_dir) {
  SettingStats s;
  const ordered_json manifest = ReadJsonFile(batch_dir / "manifest.json");
  for (const auto& t : manifest.at("trials")) {
    char name[16];
    std::snprintf(name, sizeof name, "%06d", t.at("index").get<int>());
    const ordered_json trial = ReadJsonFile(batch_dir / "trials" / name / "trial.json");
    s.caught.push_back(trial.value("caught", false) ? 1 : 0);
    const auto& est = trial["estimator"];
    s.rmse.push_back(est.is_object() && est["position_rmse_m"].is_number() ? est["position_rmse_m"].get<double>() : NAN);
    const auto& per = trial["perception"];
    s.range_rmse.push_back(per.is_object() && per["range_rmse_m"].is_number() ? per["range_rmse_m"].get<double>() : NAN);
    const bool has = trial["decision_time_s"].is_number() && trial["apex_time_s"].is_number();
    s.decision_minus_apex.push_back(has ? trial["decision_time_s"].get<double>() - trial["apex_time_s"].get<double>() : NAN);
  }
  return s;
}

std::string Fmt(double x, const char* f = "%.6g") {
  if (!std::isfinite(x)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// The grid of settings, first axis slowest.
std::vector<std::vector<scenes::Override>> SweepGrid(const std::vector<SweepAxis>& axes) {
  std::vector<std::vector<scenes::Override>> grid(1);
  for (const auto& axis : axes) {
    std::vector<std::vector<scenes::Override>> next;
    for (const auto& partial : grid) {
      for (const auto& v : axis.values) {
        auto s = partial;
        s.push_back({axis.key, v});
        next.push_back(std::move(s));
      }
    }
    grid = std::move(next);
  }
  return grid;
}

// sweep.csv and report.md from each setting's statistics.
void WriteSweepTables(const fs::path& dir, const SweepOptions& o, const std::vector<std::vector<scenes::Override>>& grid,
                      const std::vector<SettingStats>& stats) {
  std::string csv = "setting";
  for (const auto& axis : o.axes) csv += "," + CsvField(axis.key);
  csv += ",trials,caught,catch_rate,catch_rate_lo,catch_rate_hi,rmse_median_m,decision_minus_apex_median_s,"
         "range_rmse_median_m\n";
  std::string md = "# Sweep report\n\n" + std::to_string(o.trials) +
                   " trials per setting, the same throws in every setting (paired).\n\n| setting |";
  for (const auto& axis : o.axes) md += " " + axis.key + " |";
  md += " catch rate (95% CI) | median RMSE (m) | median decision - apex (s) | median range RMSE (m) | paired vs setting 0 |\n|---|";
  for (std::size_t a = 0; a < o.axes.size(); ++a) md += "---|";
  md += "---|---|---|---|---|\n";
  for (std::size_t k = 0; k < grid.size(); ++k) {
    const SettingStats& s = stats[k];
    int caught = 0;
    for (int c : s.caught) caught += c;
    const Proportion p = WilsonInterval(caught, static_cast<int>(s.caught.size()));
    csv += std::to_string(k);
    for (const auto& ov : grid[k]) csv += "," + CsvField(ov.value);
    csv += "," + std::to_string(s.caught.size()) + "," + std::to_string(caught) + "," + Fmt(p.p) + "," + Fmt(p.lo) + "," +
           Fmt(p.hi) + "," + Fmt(Median(s.rmse)) + "," + Fmt(Median(s.decision_minus_apex)) + "," + Fmt(Median(s.range_rmse)) + "\n";
    // Paired against setting 0: trials caught here but not there, and the reverse.
    int gained = 0, lost = 0;
    for (std::size_t i = 0; i < s.caught.size() && i < stats[0].caught.size(); ++i) {
      gained += s.caught[i] && !stats[0].caught[i];
      lost += !s.caught[i] && stats[0].caught[i];
    }
    md += "| " + std::to_string(k) + " |";
    for (const auto& ov : grid[k]) md += " " + ov.value + " |";
    char cell[160];
    std::snprintf(cell, sizeof cell, " %d/%d = %.0f%% (%.0f-%.0f%%) | %s | %s | %s | +%d -%d |\n", caught,
                  static_cast<int>(s.caught.size()), 100 * p.p, 100 * p.lo, 100 * p.hi,
                  Fmt(Median(s.rmse), "%.4f").c_str(), Fmt(Median(s.decision_minus_apex), "%.3f").c_str(),
                  Fmt(Median(s.range_rmse), "%.4f").c_str(), gained, lost);
    md += cell;
  }
  md += "\n`paired vs setting 0`: trials caught in this setting and missed in setting 0 (+), and the reverse (-).\n";
  WriteFileAtomic((dir / "sweep.csv").string(), csv);
  WriteFileAtomic((dir / "report.md").string(), md);
}

}  // namespace

void RunSweep(const std::function<scenes::Scene(const std::vector<scenes::Override>&)>& load, const SweepOptions& o) {
  if (o.axes.empty()) throw InputError("argument --set", "", "a sweep needs a key with several values: --set key=v1,v2");
  // Every setting's scene is loaded up front so bad values fail early.
  const std::vector<std::vector<scenes::Override>> grid = SweepGrid(o.axes);
  std::vector<scenes::Scene> scenes;
  for (const auto& overrides : grid) scenes.push_back(load(overrides));

  const fs::path dir(o.out_dir);
  EnsureDirectory((dir / "settings").string());
  const int total = static_cast<int>(grid.size()) * o.trials;
  std::vector<SettingStats> stats;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "%03zu", k);
    const fs::path setting_dir = dir / "settings" / name;
    EnsureDirectory(setting_dir.string());
    ordered_json setting = ordered_json::object();
    for (const auto& ov : grid[k]) setting[ov.key] = ov.value;
    WriteFileAtomic((setting_dir / "setting.json").string(), setting.dump(2) + "\n");
    BatchOptions b;
    b.out_dir = setting_dir.string();
    b.trials = o.trials;
    b.jobs = o.jobs;
    const int before = static_cast<int>(k) * o.trials;
    if (o.progress) b.progress = [&](int done, int) { o.progress(before + done, total); };
    RunBatch(scenes[k], b);
    stats.push_back(Collect(setting_dir));
  }
  WriteSweepTables(dir, o, grid, stats);
}

}  // namespace eyecatch::sim
