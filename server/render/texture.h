// Colour images prepared for rendering, sampled in linear light: texel grids (bilinear), and
// textures (trilinear over mip levels: bilinear within a level, blended between the two levels
// that bracket the footprint). The sky's cube faces are texel grids too (render/sky.h).
//
// Texels are stored as 8-bit sRGB, four bytes each, and decoded through a table: a third of
// the memory of linear floats. Texel fetches are the renderer's worst cache misses, so the
// smaller texels pay for their decoding several times over. A texture's level 0 is the image
// itself, bit for bit; coarser levels are averaged in linear light and rounded to the nearest
// sRGB level, finer than the 8-bit output can show.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "image/image.h"

namespace bolyai {

// width x height texels inside a border of one: (width + 2) x (height + 2) in all, so that
// bilinear lookups near an edge need no test (the border repeats the opposite edge for a
// texture that wraps, the edge itself for a clamped cube face).
class TexelGrid {
public:
    TexelGrid() = default;
    // texel(x, y), for x in -1 .. width and y in -1 .. height, is the sRGB colour of that texel.
    template <typename TexelAt>
    TexelGrid(int width, int height, TexelAt texel) : width_(width), height_(height) {
        texels_.resize(std::size_t(width + 2) * (height + 2));
        for (int y = -1; y <= height; ++y)
            for (int x = -1; x <= width; ++x) texels_[std::size_t(y + 1) * (width + 2) + (x + 1)] = pack(texel(x, y));
    }
    int width() const { return width_; }
    int height() const { return height_; }
    // Bilinear between the centres of the texels around (x, y), in texels from the grid's
    // corner (texel i's centre at i + 0.5); x in [-0.5, width + 0.5], y likewise.
    glm::vec3 bilinear(float x, float y) const;

private:
    static std::uint32_t pack(const std::uint8_t* rgb) {
        return rgb[0] | std::uint32_t(rgb[1]) << 8 | std::uint32_t(rgb[2]) << 16;
    }
    int width_ = 0, height_ = 0;
    std::vector<std::uint32_t> texels_;  // R, G, B in the low three bytes
};

class MipTexture {
public:
    explicit MipTexture(const Image8& srgb);

    int width() const { return levels_[0].width(); }
    int height() const { return levels_[0].height(); }
    // uv wraps (repeat); lod 0 is full resolution, each step halves it.
    glm::vec3 sample(glm::vec2 uv, float lod) const;

private:
    glm::vec3 bilinear(const TexelGrid& level, glm::vec2 uv) const;

    std::vector<TexelGrid> levels_;  // bordered by the opposite edges: the texture repeats
};

}  // namespace bolyai
