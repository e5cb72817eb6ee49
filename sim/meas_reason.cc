#include "sim/internal/meas_reason.h"

#include <string_view>

namespace eyecatch::sim::internal {
namespace {

using estimator::MeasurementOutcome;
using perception::Reason;

// MeasReason's names are the ones perception and the estimator give: checked at compile time.
constexpr bool SameName(MeasReason m, std::string_view name) {
  return ChoiceNames<MeasReason>::kNames[static_cast<std::size_t>(m)] == name;
}
static_assert(static_cast<int>(Reason::kSuppressed) == static_cast<int>(MeasReason::kSuppressed) &&
              SameName(MeasReason::kSuppressed, "suppressed") && SameName(MeasReason::kNoBlob, "no_blob"));

}  // namespace

MeasReason FromPerception(Reason reason) { return static_cast<MeasReason>(static_cast<int>(reason)); }

MeasReason FromOutcome(MeasurementOutcome outcome) {
  switch (outcome) {
    case MeasurementOutcome::kInitialised:
    case MeasurementOutcome::kApplied:
    case MeasurementOutcome::kReinitialised: return MeasReason::kNone;
    case MeasurementOutcome::kRejected: return MeasReason::kNisGate;
    case MeasurementOutcome::kUpdateFailed: return MeasReason::kUpdateFailed;
    case MeasurementOutcome::kTooLate: return MeasReason::kTooLate;
    case MeasurementOutcome::kInvalid: return MeasReason::kInvalid;
  }
  return MeasReason::kInvalid;
}

}  // namespace eyecatch::sim::internal
