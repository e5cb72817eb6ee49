#pragma once
// The Embree ISA policy. Embree does not promise the same bits from its SSE, AVX2 and AVX-512 code
// paths (checked here: the default scene's frame at 0.4 s, 256x256 and 64x64, came out pixel-identical
// under all five), so the ISA is chosen once, when a renderer is created, passed to Embree as its `isa=`
// device config, and recorded in every output (image metadata eyecatch:embree_isa, trial.json and
// manifest.json embree_isa).
//
// In: the environment variable EYECATCH_EMBREE_ISA (sse2 | sse4.2 | avx | avx2 | avx512) and the CPU.
// Out: EYECATCH_EMBREE_ISA when set (pinned), otherwise the best ISA of kIsasBestFirst this CPU runs:
// avx512 on a Skylake-X class CPU (native 16-wide packets), avx2 on most laptops.
// A pinned name that is unknown, or that this CPU cannot run, is bad input (exit 2), never a silent
// fallback. References (tests/golden) are compared with `regress`'s tolerances, so any ISA passes.

#include <array>
#include <string_view>

#include "core/choice.h"

namespace eyecatch::render::internal {

// Embree's x86 code paths, best first: the order the start-up choice tries them in.
enum class EmbreeIsa { kAvx512, kAvx2, kAvx, kSse42, kSse2 };
inline constexpr std::array<EmbreeIsa, 5> kIsasBestFirst = {EmbreeIsa::kAvx512, EmbreeIsa::kAvx2, EmbreeIsa::kAvx,
                                                           EmbreeIsa::kSse42, EmbreeIsa::kSse2};

// The best ISA of kIsasBestFirst this CPU runs (sse2 on any x86-64).
EmbreeIsa BestSupportedIsa();

// The ISA to use: EYECATCH_EMBREE_ISA when set and non-empty, else BestSupportedIsa(). Throws
// InputError naming the variable when the pinned name is unknown, and when this CPU cannot run it.
EmbreeIsa ChosenIsa();

// Whether this CPU can run Embree's code path for `isa`.
bool CpuSupportsIsa(EmbreeIsa isa);

}  // namespace eyecatch::render::internal

namespace eyecatch {
// The names Embree's `isa=` device config and every output use.
template <>
struct ChoiceNames<render::internal::EmbreeIsa> {
  static constexpr std::array<std::string_view, 5> kNames{"avx512", "avx2", "avx", "sse4.2", "sse2"};
};
}  // namespace eyecatch
