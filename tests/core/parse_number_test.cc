#include <gtest/gtest.h>

#include <clocale>
#include <cmath>
#include <locale>
#include <stdexcept>
#include <string>

#include "core/parse_number.h"

namespace eyecatch {
namespace {

TEST(ParseDouble, ReadsTheWholeTextOrNothing) {
  EXPECT_EQ(ParseDouble("1.5"), 1.5);
  EXPECT_EQ(ParseDouble("-0.25"), -0.25);
  EXPECT_EQ(ParseDouble("+3"), 3.0);
  EXPECT_EQ(ParseDouble("2.5e-3"), 2.5e-3);
  EXPECT_EQ(ParseDouble(".5"), 0.5);
  EXPECT_EQ(ParseDouble("1E2"), 100.0);
  EXPECT_TRUE(std::isinf(*ParseDouble("inf")));
  for (const char* bad : {"", " 1", "1 ", "1,5", "1.5x", "abc", "+", "+-1", "++1", "0x10", "1e999", "-"}) {
    EXPECT_FALSE(ParseDouble(bad).has_value()) << "'" << bad << "'";
  }
  // The shortest text that round-trips gives back the same double.
  EXPECT_EQ(ParseDouble("0.1"), 0.1);
  EXPECT_EQ(ParseDouble("2.2250738585072014e-308"), 2.2250738585072014e-308);
}

// A locale whose decimal separator is a comma, if one is installed (strtod would read "1.5" as 1 and
// "1,5" as 1.5 under it).
std::string CommaLocale() {
  for (const char* name : {"de_DE.UTF-8", "de_DE.utf8", "de_DE", "fr_FR.UTF-8", "fr_FR.utf8", "nl_NL.UTF-8"}) {
    try {
      std::locale l(name);
      return name;
    } catch (const std::runtime_error&) {
    }
  }
  return "";
}

TEST(ParseDouble, DoesNotDependOnTheLocale) {
  const std::string name = CommaLocale();
  if (name.empty()) GTEST_SKIP() << "no locale with a decimal comma is installed (e.g. de_DE.UTF-8)";
  const std::locale before = std::locale::global(std::locale(name));  // also sets the C locale
  ASSERT_EQ(*std::localeconv()->decimal_point, ',');
  const auto dot = ParseDouble("1.5"), comma = ParseDouble("1,5");
  std::locale::global(before);
  EXPECT_EQ(dot, 1.5);
  EXPECT_FALSE(comma.has_value());
}

}  // namespace
}  // namespace eyecatch
