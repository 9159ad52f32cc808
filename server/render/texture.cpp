#include "render/texture.h"

#include <algorithm>
#include <cmath>

#include "render/colour.h"

namespace bolyai {

MipTexture::MipTexture(const Image8& srgb) {
    Level base{srgb.width, srgb.height, std::vector<glm::vec3>(std::size_t(srgb.width) * srgb.height)};
    for (int y = 0; y < srgb.height; ++y)
        for (int x = 0; x < srgb.width; ++x) {
            const std::uint8_t* p = srgb.at(x, y);
            base.texels[std::size_t(y) * srgb.width + x] =
                glm::vec3(srgb_to_linear(p[0] / 255.0f), srgb_to_linear(p[1] / 255.0f), srgb_to_linear(p[2] / 255.0f));
        }
    levels_.push_back(std::move(base));
    // Box-filter down to 1x1; averaging in linear space keeps brightness right.
    while (levels_.back().width > 1 || levels_.back().height > 1) {
        const Level& fine = levels_.back();
        Level coarse{std::max(1, fine.width / 2), std::max(1, fine.height / 2), {}};
        coarse.texels.resize(std::size_t(coarse.width) * coarse.height);
        for (int y = 0; y < coarse.height; ++y)
            for (int x = 0; x < coarse.width; ++x) {
                glm::vec3 sum(0);
                for (int dy = 0; dy < 2; ++dy)
                    for (int dx = 0; dx < 2; ++dx) {
                        int fx = std::min(2 * x + dx, fine.width - 1), fy = std::min(2 * y + dy, fine.height - 1);
                        sum += fine.texels[std::size_t(fy) * fine.width + fx];
                    }
                coarse.texels[std::size_t(y) * coarse.width + x] = sum * 0.25f;
            }
        levels_.push_back(std::move(coarse));
    }
}

glm::vec3 MipTexture::bilinear(const Level& level, glm::vec2 uv) const {
    // uv is in [0, 1) (sample() wraps it), so the lower texel is at least -1 and the upper at
    // most n: one compare each wraps them, no division.
    float fx = uv.x * level.width - 0.5f, fy = uv.y * level.height - 0.5f;
    float x0f = std::floor(fx), y0f = std::floor(fy);
    float tx = fx - x0f, ty = fy - y0f;
    auto wrap = [](int i, int n) { return i < 0 ? i + n : i >= n ? i - n : i; };
    int x0 = wrap(int(x0f), level.width), x1 = wrap(int(x0f) + 1, level.width);
    int y0 = wrap(int(y0f), level.height), y1 = wrap(int(y0f) + 1, level.height);
    auto texel = [&](int x, int y) { return level.texels[std::size_t(y) * level.width + x]; };
    return glm::mix(glm::mix(texel(x0, y0), texel(x1, y0), tx), glm::mix(texel(x0, y1), texel(x1, y1), tx), ty);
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
