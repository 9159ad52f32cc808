#include "render/texture.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "render/colour.h"

namespace bolyai {
namespace {

const std::array<float, 256>& srgb8_to_linear_table() {
    static const std::array<float, 256> table = [] {
        std::array<float, 256> t{};
        for (int i = 0; i < 256; ++i) t[i] = srgb_to_linear(float(i) / 255.0f);
        return t;
    }();
    return table;
}

std::uint8_t to_srgb8(float linear) { return std::uint8_t(std::lround(linear_to_srgb(linear) * 255.0f)); }

// A level of w x h texels, its border repeating the opposite edges.
template <typename TexelAt>
TexelGrid wrapped(int w, int h, TexelAt texel) {
    return TexelGrid(w, h, [&](int x, int y) { return texel((x + w) % w, (y + h) % h); });
}

}  // namespace

glm::vec3 TexelGrid::bilinear(float x, float y) const {
    // Bordered coordinates: the texel below is at least 0, the one above at most n + 1.
    const int stride = width_ + 2;
    float fx = x + 0.5f, fy = y + 0.5f;
    int x0 = std::min(int(fx), width_), y0 = std::min(int(fy), height_);
    float tx = fx - float(x0), ty = fy - float(y0);
    const std::uint32_t* row = &texels_[std::size_t(y0) * stride + x0];
    const auto& decode = srgb8_to_linear_table();
    auto texel = [&](std::uint32_t t) { return glm::vec3(decode[t & 0xff], decode[t >> 8 & 0xff], decode[t >> 16 & 0xff]); };
    return glm::mix(glm::mix(texel(row[0]), texel(row[1]), tx), glm::mix(texel(row[stride]), texel(row[stride + 1]), tx), ty);
}

MipTexture::MipTexture(const Image8& srgb) {
    const auto& decode = srgb8_to_linear_table();
    int width = srgb.width, height = srgb.height;
    levels_.push_back(wrapped(width, height, [&](int x, int y) { return srgb.at(x, y); }));
    std::vector<glm::vec3> linear(std::size_t(width) * height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::uint8_t* p = srgb.at(x, y);
            linear[std::size_t(y) * width + x] = glm::vec3(decode[p[0]], decode[p[1]], decode[p[2]]);
        }
    // Box-filter down to 1x1 in linear light, which keeps brightness right; each level is
    // averaged from the finer one's unrounded values, so rounding does not accumulate.
    while (width > 1 || height > 1) {
        const int coarse_width = std::max(1, width / 2), coarse_height = std::max(1, height / 2);
        std::vector<glm::vec3> coarse(std::size_t(coarse_width) * coarse_height);
        std::vector<std::array<std::uint8_t, 3>> rounded(coarse.size());
        for (int y = 0; y < coarse_height; ++y)
            for (int x = 0; x < coarse_width; ++x) {
                glm::vec3 sum(0);
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx) {
                        int fx = std::min(2 * x + dx, width - 1), fy = std::min(2 * y + dy, height - 1);
                        sum += linear[std::size_t(fy) * width + fx];
                    }
                glm::vec3 average = sum * 0.25f;
                coarse[std::size_t(y) * coarse_width + x] = average;
                rounded[std::size_t(y) * coarse_width + x] = {to_srgb8(average.x), to_srgb8(average.y), to_srgb8(average.z)};
            }
        width = coarse_width, height = coarse_height;
        linear = std::move(coarse);
        levels_.push_back(wrapped(width, height, [&](int x, int y) { return rounded[std::size_t(y) * width + x].data(); }));
    }
}

glm::vec3 MipTexture::bilinear(const TexelGrid& level, glm::vec2 uv) const {
    // uv is in [0, 1) (sample() wraps it).
    return level.bilinear(uv.x * float(level.width()), uv.y * float(level.height()));
}

glm::vec3 MipTexture::sample(glm::vec2 uv, float lod) const {
    // Keep uv small so float precision is not lost far from the origin of texture space.
    uv -= glm::floor(uv);
    float max_lod = float(levels_.size() - 1);
    lod = std::clamp(lod, 0.0f, max_lod);
    int fine = int(lod);
    float blend = lod - fine;
    glm::vec3 colour = bilinear(levels_[fine], uv);
    if (blend > 0 && fine + 1 < int(levels_.size())) colour = glm::mix(colour, bilinear(levels_[fine + 1], uv), blend);
    return colour;
}

}  // namespace bolyai
