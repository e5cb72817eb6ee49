#include "render/internal/embree_isa.h"

#include <algorithm>
#include <cstdlib>

#include "core/error.h"

namespace eyecatch::render::internal {

bool CpuSupportsIsa(const std::string& isa) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  if (isa == "sse2") return __builtin_cpu_supports("sse2");
  if (isa == "sse4.2") return __builtin_cpu_supports("sse4.2");
  if (isa == "avx") return __builtin_cpu_supports("avx");
  if (isa == "avx2") return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2");
  if (isa == "avx512") {
    // Embree's AVX-512 path is the Skylake-X set.
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512vl");
  }
#endif
  return false;
}

std::string BestSupportedIsa() {
  for (const char* isa : kIsasBestFirst) {
    if (CpuSupportsIsa(isa)) return isa;
  }
  return "sse2";  // x86-64's baseline; Embree itself refuses a CPU without it
}

std::string ChosenIsa() {
  const char* env = std::getenv("EYECATCH_EMBREE_ISA");
  if (env == nullptr || *env == '\0') return BestSupportedIsa();
  const std::string isa = env;
  const char* where = "environment EYECATCH_EMBREE_ISA";
  if (std::find(kIsasBestFirst.begin(), kIsasBestFirst.end(), isa) == kIsasBestFirst.end()) {
    throw InputError(where, "", "unknown Embree ISA '" + isa + "' (sse2 | sse4.2 | avx | avx2 | avx512)");
  }
  if (!CpuSupportsIsa(isa)) {
    throw InputError(where, "",
                     "this CPU cannot run the pinned Embree ISA '" + isa + "' (the best it runs is '" +
                         BestSupportedIsa() + "'); unset EYECATCH_EMBREE_ISA to use that one");
  }
  return isa;
}

}  // namespace eyecatch::render::internal
