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

std::uint32_t pack(const std::uint8_t* rgb) { return rgb[0] | std::uint32_t(rgb[1]) << 8 | std::uint32_t(rgb[2]) << 16; }

std::uint8_t to_srgb8(float linear) { return std::uint8_t(std::lround(linear_to_srgb(linear) * 255.0f)); }

// The level's texels with a border of one that repeats the opposite edge.
std::vector<std::uint32_t> with_wrapped_border(int w, int h, const std::vector<std::uint32_t>& texels) {
    std::vector<std::uint32_t> bordered(std::size_t(w + 2) * (h + 2));
    for (int y = 0; y < h + 2; ++y)
        for (int x = 0; x < w + 2; ++x)
            bordered[std::size_t(y) * (w + 2) + x] = texels[std::size_t((y + h - 1) % h) * w + (x + w - 1) % w];
    return bordered;
}

}  // namespace

MipTexture::MipTexture(const Image8& srgb) {
    const auto& decode = srgb8_to_linear_table();
    int width = srgb.width, height = srgb.height;
    std::vector<std::uint32_t> packed(std::size_t(width) * height);
    std::vector<glm::vec3> linear(packed.size());
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const std::uint8_t* p = srgb.at(x, y);
            packed[std::size_t(y) * width + x] = pack(p);
            linear[std::size_t(y) * width + x] = glm::vec3(decode[p[0]], decode[p[1]], decode[p[2]]);
        }
    levels_.push_back({width, height, with_wrapped_border(width, height, packed)});
    // Box-filter down to 1x1 in linear light, which keeps brightness right; each level is
    // averaged from the finer one's unrounded values, so rounding does not accumulate.
    while (width > 1 || height > 1) {
        const int coarse_width = std::max(1, width / 2), coarse_height = std::max(1, height / 2);
        std::vector<glm::vec3> coarse(std::size_t(coarse_width) * coarse_height);
        packed.assign(coarse.size(), 0);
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
                const std::uint8_t rgb[3] = {to_srgb8(average.x), to_srgb8(average.y), to_srgb8(average.z)};
                packed[std::size_t(y) * coarse_width + x] = pack(rgb);
            }
        width = coarse_width, height = coarse_height;
        linear = std::move(coarse);
        levels_.push_back({width, height, with_wrapped_border(width, height, packed)});
    }
}

glm::vec3 MipTexture::bilinear(const Level& level, glm::vec2 uv) const {
    // uv is in [0, 1) (sample() wraps it), so the texel below is at least -1 and the one above
    // at most n: bordered texels 0 .. n + 1, no wrapping to do.
    const int stride = level.width + 2;
    float fx = uv.x * float(level.width) + 0.5f, fy = uv.y * float(level.height) + 0.5f;
    int x0 = std::min(int(fx), level.width), y0 = std::min(int(fy), level.height);
    float tx = fx - float(x0), ty = fy - float(y0);
    const std::uint32_t* row = &level.texels[std::size_t(y0) * stride + x0];
    const auto& decode = srgb8_to_linear_table();
    auto texel = [&](std::uint32_t t) { return glm::vec3(decode[t & 0xff], decode[t >> 8 & 0xff], decode[t >> 16 & 0xff]); };
    return glm::mix(glm::mix(texel(row[0]), texel(row[1]), tx), glm::mix(texel(row[stride]), texel(row[stride + 1]), tx), ty);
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
