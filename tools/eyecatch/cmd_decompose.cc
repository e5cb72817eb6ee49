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

void AddDecomposeCommand(CLI::App& app, ExitCode& exit_code) {
  struct Args {
    std::string input;
    std::vector<std::string> signal;
    int submovements = 0;
    ProfileKind kind = ProfileKind::kSpeed;  // when not given: speed for one column, velocity for several
    std::string time = "t_s";
    double from = -INFINITY, to = INFINITY;
    motor::DecompositionOptions options;
    std::string out = "out/decompose";
    bool no_plot = false;
  };
  auto args = std::make_shared<Args>();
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
    motor::DecompositionOptions options = args->options;
    options.submovements = args->submovements;
    std::string why;
    if (!options.IsValid(&why)) throw InputError("argument --min-duration/--max-duration", "", why);

    RecordedProfile profile;
    profile.source = args->input;
    profile.time_column = args->time;
    profile.signal = args->signal;
    profile.kind = cmd->count("--kind") ? args->kind : args->signal.size() == 1 ? ProfileKind::kSpeed : ProfileKind::kVelocity;
    if (profile.kind == ProfileKind::kSpeed && args->signal.size() != 1) {
      throw InputError("argument --signal", "", "a speed profile is one column; give --kind velocity or position for several");
    }
    if (args->signal.size() > 6) throw InputError("argument --signal", "", "at most 6 columns");

    // Read and check everything before anything is written.
    std::vector<std::string> columns{args->time};
    columns.insert(columns.end(), args->signal.begin(), args->signal.end());
    const CsvColumns table = ReadCsvColumns(args->input, columns);
    std::vector<std::size_t> rows;
    for (std::size_t r = 0; r < table.values[0].size(); ++r) {
      const double t = table.values[0][r];
      if (t < args->from || t > args->to) continue;
      if (!rows.empty() && !(t > table.values[0][rows.back()])) {
        throw InputError(args->input + ":" + std::to_string(table.lines[r]) + ":" + std::to_string(table.positions[0][r]),
                         args->time, "time must increase from row to row");
      }
      rows.push_back(r);
    }
    const std::size_t needed = 3 * static_cast<std::size_t>(args->submovements) + 1;
    if (rows.size() < needed) {
      throw InputError("argument --submovements", "", std::to_string(args->submovements) + " submovements need at least " +
                                                          std::to_string(needed) + " samples; " + args->input + " has " +
                                                          std::to_string(rows.size()) + " in the window");
    }
    profile.values.resize(static_cast<Eigen::Index>(rows.size()), static_cast<Eigen::Index>(args->signal.size()));
    for (std::size_t k = 0; k < rows.size(); ++k) {
      profile.t.push_back(table.values[0][rows[k]]);
      for (std::size_t c = 0; c < args->signal.size(); ++c) profile.values(k, c) = table.values[c + 1][rows[k]];
    }

    const motor::Decomposition d = Decompose(profile, options);
    WriteDecomposition(profile, options, d, args->out, "decomposition");
    if (!args->no_plot) RunPlotScript("plot_decomposition.py", {args->out, "decomposition"});

    std::printf("%zu submovements fitted to %s (%s, %zu samples, %.3f-%.3f s), best of %d starts:\n", d.submovements.size(),
                args->input.c_str(), ToString(profile.kind).c_str(), profile.t.size(), profile.t.front(), profile.t.back(), d.starts);
    for (const auto& s : d.submovements) {
      std::printf("  onset %.3f s  end %.3f s  duration %.3f s  amplitude %.4g  peak speed %.4g\n", s.onset_s, s.end_s(),
                  s.duration_s, s.amplitude(), s.peak_speed());
    }
    std::printf("residual: RMS %.4g (signal units), %.3g%% of the profile's energy unexplained -> %s\n", d.rms_residual,
                100.0 * d.relative_residual, args->out.c_str());
    exit_code = 0;
  });
}

}  // namespace eyecatch::tools
