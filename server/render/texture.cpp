#include "render/texture.h"

#include <algorithm>
#include <cmath>

#include "render/colour.h"

namespace bolyai {
namespace {

// Four channels at a time, in GCC's vector extensions: a few vector instructions for a texel
// where the target has them (AVX2's per-lane shifts), plain code where it has not.
using Float4 = TexelGrid::Float4;
using Int4 = std::int32_t __attribute__((vector_size(16)));

Float4 mix(Float4 a, Float4 b, float t) { return a * (1 - t) + b * t; }

// A level of w x h texels, its border repeating the opposite edges.
template <typename TexelAt>
TexelGrid wrapped(int w, int h, TexelAt texel) {
    return TexelGrid(w, h, [&](int x, int y) { return texel((x + w) % w, (y + h) % h); });
}

}  // namespace

TexelGrid::Texel TexelGrid::quantised(const glm::vec3& linear) {
    auto root = [](float c) { return Texel(std::lround(std::sqrt(std::clamp(c, 0.0f, 1.0f)) * float(kRootSteps))); };
    return root(linear.x) | root(linear.y) << 10 | root(linear.z) << 20;
}

TexelGrid::Float4 TexelGrid::bilinear_unscaled(float x, float y) const {
    // Bordered coordinates: the texel below is at least 0, the one above at most n + 1.
    const int stride = width_ + 2;
    float fx = x + 0.5f, fy = y + 0.5f;
    int x0 = std::min(int(fx), width_), y0 = std::min(int(fy), height_);
    float tx = fx - float(x0), ty = fy - float(y0);
    const Texel* row = &texels_[std::size_t(y0) * stride + x0];
    auto texel = [](const Texel* t) {
        const Int4 roots = (Int4{} + std::int32_t(*t)) >> Int4{0, 10, 20, 30} & kRootSteps;
        const Float4 root = __builtin_convertvector(roots, Float4);
        return root * root;
    };
    return mix(mix(texel(row), texel(row + 1), tx), mix(texel(row + stride), texel(row + stride + 1), tx), ty);
}

MipTexture::MipTexture(const Image8& srgb) {
    int width = srgb.width, height = srgb.height;
    std::vector<glm::vec3> linear(std::size_t(width) * height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) linear[std::size_t(y) * width + x] = srgb8_to_linear(srgb.at(x, y));
    levels_.push_back(wrapped(width, height, [&](int x, int y) { return linear[std::size_t(y) * width + x]; }));
    // Box-filter down to 1x1 in linear light, which keeps brightness right; each level is
    // averaged from the finer one's unrounded values, so rounding does not accumulate.
    while (width > 1 || height > 1) {
        const int coarse_width = std::max(1, width / 2), coarse_height = std::max(1, height / 2);
        std::vector<glm::vec3> coarse(std::size_t(coarse_width) * coarse_height);
        for (int y = 0; y < coarse_height; ++y)
            for (int x = 0; x < coarse_width; ++x) {
                glm::vec3 sum(0);
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx) {
                        int fx = std::min(2 * x + dx, width - 1), fy = std::min(2 * y + dy, height - 1);
                        sum += linear[std::size_t(fy) * width + fx];
                    }
                coarse[std::size_t(y) * coarse_width + x] = sum * 0.25f;
            }
        width = coarse_width, height = coarse_height;
        linear = std::move(coarse);
        levels_.push_back(wrapped(width, height, [&](int x, int y) { return linear[std::size_t(y) * width + x]; }));
    }
}

TexelGrid::Float4 MipTexture::bilinear(const TexelGrid& level, glm::vec2 uv) const {
    // uv is in [0, 1) (sample() wraps it).
    return level.bilinear_unscaled(uv.x * float(level.width()), uv.y * float(level.height()));
}

glm::vec3 MipTexture::sample(glm::vec2 uv, float lod) const {
    // Keep uv small so float precision is not lost far from the origin of texture space.
    uv -= glm::floor(uv);
    float max_lod = float(levels_.size() - 1);
    lod = std::clamp(lod, 0.0f, max_lod);
    int fine = int(lod);
    float blend = lod - fine;
    Float4 colour = bilinear(levels_[fine], uv);
    if (blend > 0 && fine + 1 < int(levels_.size())) colour = mix(colour, bilinear(levels_[fine + 1], uv), blend);
    return TexelGrid::linear(colour);
}

}  // namespace bolyai
