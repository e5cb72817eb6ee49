// eyecatch decompose TIMELINE.csv --signal NAME --submovements N: minimum-jerk submovements fitted to a
// recorded speed, velocity or position profile with Ceres (motor/submovement_decomposition.h).

#include <cstdio>
#include <memory>

#include "core/error.h"
#include "tools/eyecatch/choice_option.h"
#include "tools/eyecatch/commands.h"
#include "tools/eyecatch/csv_table.h"
#include "tools/eyecatch/decomposition_output.h"
#include "tools/eyecatch/plots.h"

namespace eyecatch::tools {

namespace {

struct DecomposeArgs {
  std::string input;
  std::vector<std::string> signal;
  int submovements = 0;
  ProfileKind kind = ProfileKind::kSpeed;  // when not given: speed for one column, velocity for several
  bool kind_given = false;
  std::string time = "t_s";
  double from = -INFINITY, to = INFINITY;
  motor::DecompositionOptions options;
  std::string out = "out/decompose";
  bool no_plot = false;
};

// The profile the arguments name, read and checked before anything is written.
RecordedProfile ReadProfile(const DecomposeArgs& a) {
  RecordedProfile profile;
  profile.source = a.input;
  profile.time_column = a.time;
  profile.signal = a.signal;
  profile.kind = a.kind_given ? a.kind : a.signal.size() == 1 ? ProfileKind::kSpeed : ProfileKind::kVelocity;
  if (profile.kind == ProfileKind::kSpeed && a.signal.size() != 1) {
    throw InputError("argument --signal", "", "a speed profile is one column; give --kind velocity or position for several");
  }
  if (a.signal.size() > 6) throw InputError("argument --signal", "", "at most 6 columns");
  std::vector<std::string> columns{a.time};
  columns.insert(columns.end(), a.signal.begin(), a.signal.end());
  const CsvColumns table = ReadCsvColumns(a.input, columns);
  std::vector<std::size_t> rows;
  for (std::size_t r = 0; r < table.values[0].size(); ++r) {
    const double t = table.values[0][r];
    if (t < a.from || t > a.to) continue;
    if (!rows.empty() && !(t > table.values[0][rows.back()])) {
      throw InputError(a.input + ":" + std::to_string(table.lines[r]) + ":" + std::to_string(table.positions[0][r]),
                       a.time, "time must increase from row to row");
    }
    rows.push_back(r);
  }
  const std::size_t needed = 3 * static_cast<std::size_t>(a.submovements) + 1;
  if (rows.size() < needed) {
    throw InputError("argument --submovements", "", std::to_string(a.submovements) + " submovements need at least " +
                                                        std::to_string(needed) + " samples; " + a.input + " has " +
                                                        std::to_string(rows.size()) + " in the window");
  }
  profile.values.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(a.signal.size()));
  for (std::size_t k = 0; k < rows.size(); ++k) {
    profile.t.push_back(table.values[0][rows[k]]);
    for (std::size_t c = 0; c < a.signal.size(); ++c) profile.values(k, c) = table.values[c + 1][rows[k]];
  }
  return profile;
}

void RunDecompose(const DecomposeArgs& a) {
  motor::DecompositionOptions options = a.options;
  options.submovements = a.submovements;
  std::string why;
  if (!options.IsValid(&why)) throw InputError("argument --min-duration/--max-duration", "", why);
  const RecordedProfile profile = ReadProfile(a);
  const motor::Decomposition d = Decompose(profile, options);
  WriteDecomposition(profile, options, d, a.out, "decomposition");
  if (!a.no_plot) RunPlotScript("plot_decomposition.py", {a.out, "decomposition"});
  std::printf("%zu submovements fitted to %s (%s, %zu samples, %.3f-%.3f s), best of %d starts:\n", d.submovements.size(),
              a.input.c_str(), ToString(profile.kind).c_str(), profile.t.size(), profile.t.front(), profile.t.back(), d.starts);
  for (const auto& s : d.submovements) {
    std::printf("  onset %.3f s  end %.3f s  duration %.3f s  amplitude %.4g  peak speed %.4g\n", s.onset_s, s.end_s(),
                s.duration_s, s.amplitude(), s.peak_speed());
  }
  std::printf("residual: RMS %.4g (signal units), %.3g%% of the profile's energy unexplained -> %s\n", d.rms_residual,
              100.0 * d.relative_residual, a.out.c_str());
}

}  // namespace

void AddDecomposeCommand(CLI::App& app, ExitCode& exit_code) {
  auto args = std::make_shared<DecomposeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "decompose", "fit minimum-jerk submovements to a recorded speed, velocity or position profile (any CSV with a time column)");
  cmd->add_option("csv", args->input, "the CSV file: a trial's timeline.csv, or any table with a header row")->required();
  cmd->add_option("--signal", args->signal, "the profile's column(s), comma-separated (e.g. hand_speed, or hand_x,hand_y,hand_z)")
      ->required()
      ->delimiter(',');
  cmd->add_option("--submovements", args->submovements, "how many submovements to fit")->required()->check(CLI::Range(1, 64));
  AddChoice(*cmd, "--kind", &args->kind,
            "speed (amplitudes >= 0), velocity, or position (the trajectory itself is fitted, with its starting "
            "point: nothing is differentiated); default: speed for one column, velocity for several");
  cmd->add_option("--time", args->time, "the time column (seconds)")->capture_default_str();
  cmd->add_option("--from", args->from, "fit samples from this time on (s)");
  cmd->add_option("--to", args->to, "fit samples up to this time (s)");
  cmd->add_option("--starts", args->options.starts, "multi-start: random starts besides the peak-based one")
      ->capture_default_str()
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--min-duration", args->options.min_duration_s, "shortest submovement (s)")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--max-duration", args->options.max_duration_s, "longest submovement (s)")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--seed", args->options.seed, "seed of the random starts")->capture_default_str();
  cmd->add_option("--out", args->out, "output directory (decomposition.json, .csv, .png)")->capture_default_str();
  cmd->add_flag("--no-plot", args->no_plot, "no decomposition.png");
  cmd->callback([args, cmd, &exit_code] {
    args->kind_given = cmd->count("--kind") > 0;
    RunDecompose(*args);
    exit_code = 0;
  });
}

}  // namespace eyecatch::tools
