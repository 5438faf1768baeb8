// The scene model's one integer hash, for randomness that must be the same on every run and in
// any order of evaluation (the demo's scattered props, the particles' spawn draws).
#pragma once

#include <cstdint>

namespace cs {

// The "lowbias32" integer finaliser (Chris Wellons, 2020).
inline uint32_t hash_u32(uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

}  // namespace cs
