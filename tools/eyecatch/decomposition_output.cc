#include "tools/eyecatch/decomposition_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "sim/atomic_file.h"

namespace eyecatch::tools {

Eigen::VectorXd RecordedProfile::Speed() const {
  const Eigen::Index n = values.rows();
  Eigen::VectorXd speed(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    if (kind != ProfileKind::kPosition) {
      speed[k] = values.row(k).norm();
      continue;
    }
    const Eigen::Index a = std::max<Eigen::Index>(k - 1, 0), b = std::min<Eigen::Index>(k + 1, n - 1);
    speed[k] = (values.row(b) - values.row(a)).norm() / (t[b] - t[a]);
  }
  return speed;
}

motor::Decomposition Decompose(const RecordedProfile& profile, motor::DecompositionOptions options) {
  options.nonnegative = profile.kind == ProfileKind::kSpeed;
  options.position = profile.kind == ProfileKind::kPosition;
  return motor::DecomposeSubmovements(profile.t, profile.values, options);
}

void WriteDecomposition(const RecordedProfile& profile, const motor::DecompositionOptions& options,
                        const motor::Decomposition& d, const std::string& dir, const std::string& stem) {
  using nlohmann::ordered_json;
  const Eigen::MatrixXd& y = profile.values;
  const bool position = profile.kind == ProfileKind::kPosition;
  const Eigen::MatrixXd fit = position ? d.Position(profile.t) : d.Velocity(profile.t);
  const Eigen::MatrixXd fit_velocity = d.Velocity(profile.t);
  const Eigen::VectorXd speed = profile.Speed();
  const std::vector<std::string>& names = profile.signal;

  ordered_json j;
  j["source"] = profile.source;
  j["time_column"] = profile.time_column;
  j["signal"] = profile.signal;
  j["kind"] = ToString(profile.kind);
  j["samples"] = profile.t.size();
  j["t_from_s"] = profile.t.front();
  j["t_to_s"] = profile.t.back();
  j["options"] = {{"submovements", options.submovements}, {"starts", options.starts},
                  {"min_duration_s", options.min_duration_s}, {"max_duration_s", options.max_duration_s},
                  {"seed", options.seed}};
  j["best_start"] = d.best_start;
  j["residual"] = {{"rms", d.rms_residual}, {"relative", d.relative_residual}};
  if (position) j["x0"] = std::vector<double>(d.x0.data(), d.x0.data() + d.x0.size());
  ordered_json subs = ordered_json::array();
  for (const auto& s : d.submovements) {
    subs.push_back({{"onset_s", s.onset_s},
                    {"end_s", s.end_s()},
                    {"duration_s", s.duration_s},
                    {"amplitude", s.amplitude()},
                    {"peak_speed", s.peak_speed()},
                    {"b", std::vector<double>(s.b.data(), s.b.data() + s.b.size())}});
  }
  j["submovements"] = subs;

  // Per sample: t, the recording, the fit, both speeds, and each submovement's speed.
  std::string csv = profile.time_column;
  for (const auto& n : names) csv += "," + n;
  for (const auto& n : names) csv += ",fit_" + n;
  csv += ",recorded_speed,fit_total_speed";
  for (std::size_t i = 0; i < d.submovements.size(); ++i) csv += ",sub_" + std::to_string(i + 1) + "_speed";
  csv += "\n";
  std::vector<Eigen::MatrixXd> parts;
  for (std::size_t i = 0; i < d.submovements.size(); ++i) parts.push_back(d.VelocityOne(static_cast<int>(i), profile.t));
  char buf[48];
  auto num = [&](double x) {
    std::snprintf(buf, sizeof buf, ",%.9g", x);
    csv += buf;
  };
  for (std::size_t k = 0; k < profile.t.size(); ++k) {
    std::snprintf(buf, sizeof buf, "%.9g", profile.t[k]);
    csv += buf;
    for (Eigen::Index c = 0; c < y.cols(); ++c) num(y(k, c));
    for (Eigen::Index c = 0; c < fit.cols(); ++c) num(fit(k, c));
    num(speed[k]);
    num(fit_velocity.row(k).norm());
    for (const auto& p : parts) num(p.row(k).norm());
    csv += "\n";
  }
  sim::EnsureDirectory(dir);
  sim::WriteFileAtomic(dir + "/" + stem + ".csv", csv);
  sim::WriteFileAtomic(dir + "/" + stem + ".json", j.dump(2) + "\n");
}

std::optional<HandDecomposition> FitHandDecomposition(const sim::TrialResult& trial) {
  const double end = std::isfinite(trial.contact_time_s) ? trial.contact_time_s : INFINITY;
  RecordedProfile profile;
  profile.source = "timeline.csv";
  profile.signal = {"hand_x", "hand_y", "hand_z"};
  profile.kind = ProfileKind::kPosition;
  std::vector<Eigen::Vector3d> p;
  for (const auto& rec : trial.timeline) {
    if (rec.t_s > end) break;
    profile.t.push_back(rec.t_s);
    p.push_back(rec.hand_W);
  }
  int planned = 0;
  for (const auto& h : trial.hand_submovements) planned += h.onset_s < end ? 1 : 0;
  motor::DecompositionOptions options;
  options.submovements = std::max(1, planned);
  if (static_cast<int>(profile.t.size()) < 3 * options.submovements + 1) return std::nullopt;
  profile.values.resize(static_cast<Eigen::Index>(p.size()), 3);
  for (std::size_t k = 0; k < p.size(); ++k) profile.values.row(k) = p[k].transpose();
  motor::Decomposition d = Decompose(profile, options);
  return HandDecomposition{std::move(profile), options, std::move(d)};
}

void WriteHandDecomposition(const HandDecomposition& fit, const std::string& dir) {
  WriteDecomposition(fit.profile, fit.options, fit.decomposition, dir, "hand_decomposition");
}

}  // namespace eyecatch::tools
