#pragma once
// The Embree ISA policy. Embree's results differ in the last bits between its SSE, AVX2 and AVX-512
// code paths, so the device is pinned to one ISA and every image records it. The default is "avx512":
// this machine and the CI machine have AVX-512, where Embree runs native 16-wide packets
// (rtcIntersect16 at full width; under "avx2" a 16-wide packet is split in two). EYECATCH_EMBREE_ISA
// overrides it (sse2 | sse4.2 | avx | avx2 | avx512). A CPU without the pinned ISA is an error, not a
// silent fallback: results that quietly changed with the machine would break reproducibility; the
// message says how to opt into another ISA.

#include <string>

namespace eyecatch::render::internal {

inline constexpr const char* kDefaultIsa = "avx512";

// The ISA to pin: EYECATCH_EMBREE_ISA or the default. Throws InputError naming the variable when the
// name is unknown, and when this CPU cannot run it.
std::string PinnedIsa();

// Whether this CPU can run Embree's code path for `isa` (one of the names above).
bool CpuSupportsIsa(const std::string& isa);

}  // namespace eyecatch::render::internal
