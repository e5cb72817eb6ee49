#pragma once
// A submovement decomposition (motor/submovement_decomposition.h) of a recorded profile, and its files:
// DIR/<stem>.json (what was fitted, the submovements, the residual) and DIR/<stem>.csv (per sample: the
// recording's columns, fit_<column>, recorded_speed, fit_total_speed and sub_<i>_speed), both written
// atomically. The plot
// is tools/plots/plot_decomposition.py's (DIR/<stem>.png).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/choice.h"
#include "motor/submovement_decomposition.h"
#include "sim/trial_result.h"

namespace eyecatch::tools {

enum class ProfileKind { kSpeed, kVelocity, kPosition };

struct RecordedProfile {
  std::string source;               // where it came from, for the record
  std::string time_column = "t_s";
  std::vector<std::string> signal;  // column names
  ProfileKind kind = ProfileKind::kSpeed;
  std::vector<double> t;
  Eigen::MatrixXd values;           // samples x columns, as recorded

  // The recording's speed per sample (a position's by central differences, for display only: the
  // fit itself is on the positions).
  Eigen::VectorXd Speed() const;
};

motor::Decomposition Decompose(const RecordedProfile& profile, motor::DecompositionOptions options);
void WriteDecomposition(const RecordedProfile& profile, const motor::DecompositionOptions& options,
                        const motor::Decomposition& d, const std::string& dir, const std::string& stem);

// The trial's palm trajectory up to contact (the hand holds still after it), fitted as positions with
// as many submovements as the hand controller planned then (nothing when too few ticks), and its
// files DIR/hand_decomposition.{json,csv}, which the trial plot draws over the palm speed. Apart, so
// that catch fits while its last frames are written and writes the files only once the trial's are.
struct HandDecomposition {
  RecordedProfile profile;
  motor::DecompositionOptions options;
  motor::Decomposition decomposition;
};
std::optional<HandDecomposition> FitHandDecomposition(const sim::TrialResult& trial);
void WriteHandDecomposition(const HandDecomposition& fit, const std::string& dir);

}  // namespace eyecatch::tools

namespace eyecatch {
template <>
struct ChoiceNames<tools::ProfileKind> {
  static constexpr std::array<std::string_view, 3> kNames{"speed", "velocity", "position"};
};
}  // namespace eyecatch
