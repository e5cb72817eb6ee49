#include "render/internal/embree_isa.h"

#include <cstdlib>
#include <optional>
#include <string>

#include "core/error.h"

namespace eyecatch::render::internal {

bool CpuSupportsIsa(EmbreeIsa isa) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  switch (isa) {
    case EmbreeIsa::kSse2: return __builtin_cpu_supports("sse2");
    case EmbreeIsa::kSse42: return __builtin_cpu_supports("sse4.2");
    case EmbreeIsa::kAvx: return __builtin_cpu_supports("avx");
    case EmbreeIsa::kAvx2:
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2");
    case EmbreeIsa::kAvx512:
      // Embree's AVX-512 path is the Skylake-X set.
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
             __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512vl");
  }
#endif
  return false;
}

EmbreeIsa BestSupportedIsa() {
  for (const EmbreeIsa isa : kIsasBestFirst) {
    if (CpuSupportsIsa(isa)) return isa;
  }
  return EmbreeIsa::kSse2;  // x86-64's baseline; Embree itself refuses a CPU without it
}

EmbreeIsa ChosenIsa() {
  const char* env = std::getenv("EYECATCH_EMBREE_ISA");
  if (env == nullptr || *env == '\0') return BestSupportedIsa();
  const char* where = "environment EYECATCH_EMBREE_ISA";
  const std::optional<EmbreeIsa> isa = Parse<EmbreeIsa>(env);
  if (!isa) {
    throw InputError(where, "", "unknown Embree ISA '" + std::string(env) + "' (" + ChoiceList<EmbreeIsa>() + ")");
  }
  if (!CpuSupportsIsa(*isa)) {
    throw InputError(where, "",
                     "this CPU cannot run the pinned Embree ISA '" + ToString(*isa) + "' (the best it runs is '" +
                         ToString(BestSupportedIsa()) + "'); unset EYECATCH_EMBREE_ISA to use that one");
  }
  return *isa;
}

}  // namespace eyecatch::render::internal
