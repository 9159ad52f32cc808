// A colour texture prepared for rendering: mip levels sampled trilinearly (bilinear within a
// level, blended between the two levels that bracket the footprint), in linear light.
//
// Texels are stored as 8-bit sRGB, four bytes each, and decoded through a table: a third of
// the memory of linear floats. Texture fetches are the renderer's worst cache misses, so the
// smaller texels pay for their decoding several times over. Level 0 is the image itself, bit
// for bit; coarser levels are averaged in linear light and rounded to the nearest sRGB level,
// finer than the 8-bit output can show.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "image/image.h"

namespace bolyai {

class MipTexture {
public:
    explicit MipTexture(const Image8& srgb);

    int width() const { return levels_[0].width; }
    int height() const { return levels_[0].height; }
    // uv wraps (repeat); lod 0 is full resolution, each step halves it.
    glm::vec3 sample(glm::vec2 uv, float lod) const;

private:
    struct Level {
        int width, height;
        // (width + 2) x (height + 2) texels, R, G, B in the low three bytes: a border of one
        // texel repeats the opposite edge, so that bilinear lookups wrap without a test.
        std::vector<std::uint32_t> texels;
    };
    glm::vec3 bilinear(const Level& level, glm::vec2 uv) const;

    std::vector<Level> levels_;
};

}  // namespace bolyai
