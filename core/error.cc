#include "core/error.h"

#include <cstdio>
#include <cstdlib>

#include "core/check.h"

namespace eyecatch {
namespace {
std::string Compose(const std::string& where, const std::string& key, const std::string& problem) {
  std::string s = where;
  if (!key.empty()) s += (s.empty() ? "" : ": ") + std::string("key '") + key + "'";
  if (!s.empty()) s += ": ";
  return s + problem;
}
}  // namespace

InputError::InputError(std::string where, std::string key, std::string problem)
    : std::runtime_error(Compose(where, key, problem)),
      where_(std::move(where)),
      key_(std::move(key)),
      problem_(std::move(problem)) {}

namespace internal {
void CheckFailed(const char* condition, const char* file, int line, std::string_view message) {
  std::fprintf(stderr, "eyecatch: internal check failed at %s:%d: %s: %.*s\n", file, line, condition,
               static_cast<int>(message.size()), message.data());
  std::fflush(stderr);
  std::abort();
}
}  // namespace internal
}  // namespace eyecatch
