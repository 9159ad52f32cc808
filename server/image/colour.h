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

// An 8-bit sRGB colour (three bytes) in linear light, through a table of the 256 levels.
inline glm::vec3 srgb8_to_linear(const std::uint8_t* rgb) {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) t[i] = srgb_to_linear(float(i) / 255.0f);
        return t;
    }();
    return {table[rgb[0]], table[rgb[1]], table[rgb[2]]};
}

// Through a table: a pow per channel per pixel costs more than the rest of writing the image.
// 16384 steps are fine enough that only values within a hair of a rounding boundary can land
// one 8-bit level off the exact curve.
inline constexpr int kSrgbTableSteps = 16383;
inline const std::array<std::uint8_t, kSrgbTableSteps + 1>& linear_to_srgb8_table() {
    static const std::array<std::uint8_t, kSrgbTableSteps + 1> table = [] {
        std::array<std::uint8_t, kSrgbTableSteps + 1> t{};
        for (int i = 0; i <= kSrgbTableSteps; ++i) t[i] = std::uint8_t(linear_to_srgb(float(i) / kSrgbTableSteps) * 255 + 0.5f);
        return t;
    }();
    return table;
}
// min and max rather than std::clamp: they compile to two instructions, without branches, and vectorise.
inline int linear_to_srgb8_index(float c) { return int(std::max(0.0f, std::min(c, 1.0f)) * kSrgbTableSteps + 0.5f); }
inline std::uint8_t linear_to_srgb8(float c) { return linear_to_srgb8_table()[linear_to_srgb8_index(c)]; }

}  // namespace bolyai
