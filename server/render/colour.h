// sRGB transfer functions: textures are decoded to linear on load, shading is linear, output
// is encoded once per pixel.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>

namespace bolyai {

inline float srgb_to_linear(float c) {
    return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
}

inline float linear_to_srgb(float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.0031308f ? 12.92f * c : 1.055f * std::pow(c, 1 / 2.4f) - 0.055f;
}

// Through a table: a pow per channel per pixel costs more than the rest of writing the image.
// 16384 steps are fine enough that only values within a hair of a rounding boundary can land
// one 8-bit level off the exact curve.
inline std::uint8_t linear_to_srgb8(float c) {
    constexpr int kSteps = 16383;
    static const std::array<std::uint8_t, kSteps + 1> table = [] {
        std::array<std::uint8_t, kSteps + 1> t{};
        for (int i = 0; i <= kSteps; ++i) t[i] = std::uint8_t(linear_to_srgb(float(i) / kSteps) * 255 + 0.5f);
        return t;
    }();
    return table[int(std::clamp(c, 0.0f, 1.0f) * kSteps + 0.5f)];
}

}  // namespace bolyai
