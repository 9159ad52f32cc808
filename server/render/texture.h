// Colour images prepared for rendering, sampled in linear light: texel grids (bordered arrays of
// texels, looked up bilinearly), and sets of textures (trilinear over mip levels: bilinear within
// a level, blended between the two levels that bracket the footprint). The sky's cube faces are
// texel grids too (render/sky.h).
//
// Texels are stored as the square root of linear light, 10 bits per channel in 32 bits, in half
// the memory of 16-bit linear channels. That is finer than 8-bit sRGB at every level: the darkest
// step of the root is a 300th of 8-bit sRGB's, and all 256 levels of an 8-bit image stay apart
// (tests/unit/texture_test.cpp). Lookups run sixteen lanes at once: a lane's texels are gathered
// from one array, and decoded by a shift, a conversion and a square per channel.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "image/image.h"
#include "util/lanes.h"

namespace bolyai {

// width x height texels inside a border of one: (width + 2) x (height + 2) in all, so that
// bilinear lookups near an edge need no test (the border repeats the opposite edge for a
// texture that wraps, the edge itself for a clamped cube face).
class TexelGrid {
public:
    TexelGrid() = default;
    // texel(x, y), for x in -1 .. width and y in -1 .. height, is the linear colour of that
    // texel, each channel within 0 .. 1.
    template <typename TexelAt>
    TexelGrid(int width, int height, TexelAt texel) : width_(width), height_(height) {
        texels_.resize(std::size_t(width + 2) * (height + 2));
        for (int y = -1; y <= height; ++y)
            for (int x = -1; x <= width; ++x) texels_[std::size_t(y + 1) * (width + 2) + (x + 1)] = quantised(texel(x, y));
    }
    int width() const { return width_; }
    int height() const { return height_; }
    static constexpr int kRootSteps = 1023;  // a channel's stored root for 1
    static constexpr float kUnit = float(kRootSteps * kRootSteps);  // its square: a decoded 1

    using Texel = std::uint32_t;  // roots of red, green, blue in bits 0-9, 10-19, 20-29
    // Row by row from texel (-1, -1), (width + 2) to a row.
    const std::vector<Texel>& bordered_texels() const { return texels_; }

private:
    static Texel quantised(const glm::vec3& linear);

    int width_ = 0, height_ = 0;
    std::vector<Texel> texels_;
};

// One lane of a bilinear lookup in bordered texels laid out as a TexelGrid's, from start, for
// loops over many lanes at once: inlined, it compiles to vector instructions and gathers.
// Bilinear between the centres of the texels around (x, y), in texels from the grid's corner
// (texel i's centre at i + 0.5), x in [-0.5, width + 0.5] and y likewise; clamped there, so that
// no coordinate, NaN included, reads outside the grid (max(0, NaN) is 0). The result is in units
// of TexelGrid::kUnit.
inline void bilinear_lane(const TexelGrid::Texel* texels, std::int32_t start, std::int32_t width, std::int32_t height,
                          float x, float y, float unscaled[3]) {
    // The texel below at 0 .. width, the one above at most in the border, width + 1.
    const float fx = std::min(std::max(0.0f, x + 0.5f), float(width) + 0.5f);
    const float fy = std::min(std::max(0.0f, y + 0.5f), float(height) + 0.5f);
    const std::int32_t x0 = std::int32_t(fx), y0 = std::int32_t(fy);
    const float tx = fx - float(x0), ty = fy - float(y0);
    const std::int32_t stride = width + 2, first = start + y0 * stride + x0;
    const TexelGrid::Texel corners[4] = {texels[first], texels[first + 1], texels[first + stride], texels[first + stride + 1]};
    for (int c = 0; c < 3; ++c) {
        float channel[4];
        for (int i = 0; i < 4; ++i) {
            const float root = float(std::int32_t(corners[i] >> (10 * c) & TexelGrid::kRootSteps));
            channel[i] = root * root;
        }
        const float above = channel[0] + (channel[1] - channel[0]) * tx;
        const float below = channel[2] + (channel[3] - channel[2]) * tx;
        unscaled[c] = above + (below - above) * ty;
    }
}

// A scene's textures, each repeating, mip-mapped in linear light and sampled trilinearly. All their
// levels share one array of texels, so that sixteen shading points sample their own textures at
// once, in vector loops that gather texels from one base.
class TextureSet {
public:
    // Texels in all levels of all textures, borders included: indices into them must fit the
    // 32 bits of a vector gather. Scenes stay far below (the loader's image limit).
    static constexpr std::size_t kMaxTexels = std::size_t(1) << 31;

    // Adds a texture and returns its index.
    int add(const Image8& srgb);
    int width(int texture) const { return level_width_[first_level_[texture]]; }
    int height(int texture) const { return level_height_[first_level_[texture]]; }

    // Lane k samples texture[k] at (u[k], v[k]) (wrapping) and level of detail lod[k] (0 is full
    // resolution, each step halves it) into red[k], green[k], blue[k]. Lanes whose texture is
    // negative keep their colour.
    void sample(const int* texture, const float* u, const float* v, const float* lod, float* red, float* green,
                float* blue) const;
    // One point's sample, through the same loops.
    glm::vec3 sample(int texture, glm::vec2 uv, float lod) const;

private:
    // Per texture, its finest level and how many levels it has; per level, where its bordered
    // texels start and its size without the border. Arrays of numbers rather than of structures:
    // the lanes gather them.
    std::vector<std::int32_t> first_level_, level_count_;
    std::vector<std::int32_t> level_start_, level_width_, level_height_;
    std::vector<TexelGrid::Texel> texels_;
};

}  // namespace bolyai
