#include "render/lane_math.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace bolyai {
namespace {

// log2 of a positive normal float: its exponent, plus log2 of the mantissa m taken in
// [sqrt(1/2), sqrt(2)) by the series 2/ln2 * atanh(t), t = (m - 1) / (m + 1), |t| < 0.172. The
// terms after t^9 / 9 add less than 1e-9.
inline float log2_positive(float x) {
    const auto bits = std::bit_cast<std::int32_t>(x);
    int exponent = ((bits >> 23) & 0xff) - 127;
    float mantissa = std::bit_cast<float>((bits & 0x007fffff) | 0x3f800000);
    const bool above = mantissa > std::numbers::sqrt2_v<float>;
    mantissa = above ? 0.5f * mantissa : mantissa;
    exponent += above ? 1 : 0;
    const float t = (mantissa - 1) / (mantissa + 1), t2 = t * t;
    const float series = t * (2 + t2 * (2.0f / 3 + t2 * (2.0f / 5 + t2 * (2.0f / 7 + t2 * (2.0f / 9)))));
    return float(exponent) + series * std::numbers::log2e_v<float>;
}

// 2^y for y in [-126, 127]: 2^round(y) in the exponent bits times 2^f, |f| <= 1/2, by its Taylor
// series in f ln 2 to the sixth power (relative error below 2e-7).
inline float exp2_bounded(float y) {
    const float whole = std::nearbyint(y), f = (y - whole) * std::numbers::ln2_v<float>;
    const float series =
        1 + f * (1 + f * (1.0f / 2 + f * (1.0f / 6 + f * (1.0f / 24 + f * (1.0f / 120 + f * (1.0f / 720))))));
    return std::bit_cast<float>(std::bit_cast<std::int32_t>(series) + (std::int32_t(whole) << 23));
}

}  // namespace

void highlight_lobes(const float* __restrict r_dot_v, const float* __restrict exponent, float* __restrict lobe) {
    // Below 2^-126 the lobe is 0, as flush-to-zero would make it.
    for (int k = 0; k < kLanes; ++k) {
        const float base = std::min(r_dot_v[k], 1.0f);
        const float y = exponent[k] * log2_positive(std::max(base, 1e-30f));
        const float power = y < -126 ? 0.0f : exp2_bounded(y);
        lobe[k] = exponent[k] == 0 ? 1.0f : base > 0 ? power : 0.0f;
    }
}

void mip_levels(const float* __restrict texels, float* __restrict level) {
    // The floor keeps log2 finite, far below any level a texture has.
    for (int k = 0; k < kLanes; ++k) level[k] = log2_positive(std::max(texels[k], 1e-8f));
}

}  // namespace bolyai
