// Selecting lane by lane in structure-of-arrays loops.
#pragma once

#include <bit>
#include <cstdint>
#include <type_traits>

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
template <int kLanes>
std::uint32_t lane_bits(const int* mask) {
    static_assert(kLanes <= 32);
    static constexpr auto kBits = [] {
        struct Bits {
            alignas(64) std::uint32_t bit[kLanes];
        } bits{};
        for (int k = 0; k < kLanes; ++k) bits.bit[k] = 1u << k;
        return bits;
    }();
    std::uint32_t bits = 0;
    #pragma omp simd reduction(| : bits)
    for (int k = 0; k < kLanes; ++k) bits |= kBits.bit[k] & std::uint32_t(mask[k]);
    return bits;
}

// f(lane) for each lane whose bit is set, lowest first.
template <typename F>
void for_each_lane(std::uint32_t lanes, F f) {
    for (; lanes != 0; lanes &= lanes - 1) f(std::countr_zero(lanes));
}

}  // namespace bolyai
