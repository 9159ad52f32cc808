// A colour texture prepared for rendering: linear RGB mip levels, sampled trilinearly
// (bilinear within a level, blended between the two levels that bracket the footprint).
#pragma once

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
        // (width + 2) x (height + 2): a border of one texel repeats the opposite edge, so that
        // bilinear lookups wrap without a test.
        std::vector<glm::vec3> texels;
    };
    static Level with_wrapped_border(const Level& level);
    glm::vec3 bilinear(const Level& level, glm::vec2 uv) const;

    std::vector<Level> levels_;
};

}  // namespace bolyai
