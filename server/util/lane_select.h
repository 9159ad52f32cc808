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

}  // namespace bolyai
