#pragma once
// Broken invariants abort loudly, in every build type. Bad user input is not an invariant: it throws
// InputError (core/error.h). Expected failures are values (std::optional, a status with a reason).

#include <string_view>

namespace eyecatch::internal {
[[noreturn]] void CheckFailed(const char* condition, const char* file, int line, std::string_view message);
}  // namespace eyecatch::internal

#define EYECATCH_CHECK(condition, message)                                            \
  do {                                                                                \
    if (!(condition)) [[unlikely]] {                                                  \
      ::eyecatch::internal::CheckFailed(#condition, __FILE__, __LINE__, (message));   \
    }                                                                                 \
  } while (false)
