// Selecting lane by lane in structure-of-arrays loops.
#pragma once

#include <bit>
#include <cstdint>
#include <type_traits>

#include "util/lanes.h"

namespace bolyai {

// a where mask is all ones, b where it is zero (for float, int and unsigned lanes). Bit
// operations, so that a loop of them stores whole vectors: GCC makes a select in a loop a masked
// store, which stalls the next loads of the same lanes.
template <typename T>
T pick(int mask, T a, T b) {
    using Bits = std::conditional_t<std::is_same_v<T, float>, std::int32_t, T>;
    const auto m = Bits(mask);
    return std::bit_cast<T>(Bits((std::bit_cast<Bits>(a) & m) | (std::bit_cast<Bits>(b) & ~m)));
}

// The lanes whose mask is all ones (the others zero), lane k as bit k, in a vector reduction
// (GCC leaves a loop of shifts by k scalar).
template <int kWidth = kLanes>
LaneMask lane_bits(const int* mask) {
    static_assert(kWidth <= kLanes);
    static constexpr auto kBits = [] {
        struct Bits {
            alignas(64) LaneMask bit[kWidth];
        } bits{};
        for (int k = 0; k < kWidth; ++k) bits.bit[k] = LaneMask(1) << k;
        return bits;
    }();
    LaneMask bits = 0;
    #pragma omp simd reduction(| : bits)
    for (int k = 0; k < kWidth; ++k) bits |= kBits.bit[k] & LaneMask(mask[k]);
    return bits;
}

// f(lane) for each lane whose bit is set, lowest first.
template <typename F>
void for_each_lane(LaneMask lanes, F f) {
    for (; lanes != 0; lanes &= lanes - 1) f(std::countr_zero(lanes));
}

}  // namespace bolyai
