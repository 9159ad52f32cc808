// sRGB transfer functions: textures are decoded to linear on load, shading is linear, output
// is encoded once per pixel.
#pragma once

#include <algorithm>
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

inline std::uint8_t linear_to_srgb8(float c) { return std::uint8_t(linear_to_srgb(c) * 255 + 0.5f); }

}  // namespace bolyai
