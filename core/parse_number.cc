#include "core/parse_number.h"

#include <charconv>
#include <system_error>

namespace eyecatch {

std::optional<double> ParseDouble(std::string_view text) {
  // from_chars takes a '-' but not a '+', which strtod and YAML accept: drop one before a digit or '.'.
  if (text.size() >= 2 && text.front() == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  double x = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), x, std::chars_format::general);
  if (text.empty() || error != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return x;
}

}  // namespace eyecatch
