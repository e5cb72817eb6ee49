#pragma once
// Numbers from text the same way everywhere and whatever the process's locale: std::from_chars, which
// never reads the C locale (strtod does: under a German locale "1.5" stops at the '.'). Used for scene
// values, CSV cells and command-line lists.

#include <optional>
#include <string_view>

namespace eyecatch {

// The double spelled by all of `text`: an optional sign ('+' or '-'), decimal digits with an optional
// '.', an optional exponent ("2.5e-3"), or "inf"/"nan" (callers that need finite values check).
// nullopt for anything else (blanks included, a trailing character, an empty text) and for a
// magnitude outside the range of double.
std::optional<double> ParseDouble(std::string_view text);

}  // namespace eyecatch
