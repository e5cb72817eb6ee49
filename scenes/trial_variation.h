#pragma once
// The scene of trial i of a batch: the base scene with its throw, ball, light and world look drawn from
// the ranges of `vary` (scenes/scene.h), from a random stream keyed by (base seed, trial index) only.
// So trial i is the same throw in every batch, shard and sweep setting built on the same base (paired
// comparisons), whatever else the settings change. The trial's own seed (its renderer's streams) is
// derived the same way.

#include <cstdint>

#include "scenes/scene.h"

namespace eyecatch::scenes {

// Throws InputError when the drawn throw has no ballistic solution (drag too strong).
Scene VaryScene(const Scene& base, std::uint64_t trial_index);

// The seed of trial i: a hash of the base seed and the index.
std::uint64_t TrialSeed(std::uint64_t base_seed, std::uint64_t trial_index);

}  // namespace eyecatch::scenes
