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
    for (Level& level : levels_) level = with_wrapped_border(level);
}

MipTexture::Level MipTexture::with_wrapped_border(const Level& level) {
    const int w = level.width, h = level.height;
    Level bordered{w, h, std::vector<glm::vec3>(std::size_t(w + 2) * (h + 2))};
    for (int y = 0; y < h + 2; ++y)
        for (int x = 0; x < w + 2; ++x)
            bordered.texels[std::size_t(y) * (w + 2) + x] = level.texels[std::size_t((y + h - 1) % h) * w + (x + w - 1) % w];
    return bordered;
}

glm::vec3 MipTexture::bilinear(const Level& level, glm::vec2 uv) const {
    // uv is in [0, 1) (sample() wraps it), so the texel below is at least -1 and the one above
    // at most n: bordered texels 0 .. n + 1, no wrapping to do.
    const int stride = level.width + 2;
    float fx = uv.x * float(level.width) + 0.5f, fy = uv.y * float(level.height) + 0.5f;
    int x0 = std::min(int(fx), level.width), y0 = std::min(int(fy), level.height);
    float tx = fx - float(x0), ty = fy - float(y0);
    const glm::vec3* row = &level.texels[std::size_t(y0) * stride + x0];
    return glm::mix(glm::mix(row[0], row[1], tx), glm::mix(row[stride], row[stride + 1], tx), ty);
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
