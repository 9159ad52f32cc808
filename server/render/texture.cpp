#include "render/texture.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "image/colour.h"

namespace bolyai {
namespace {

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

int TextureSet::add(const Image8& srgb) {
    auto add_level = [&](const TexelGrid& level) {
        level_start_.push_back(std::int32_t(texels_.size()));
        level_width_.push_back(level.width());
        level_height_.push_back(level.height());
        texels_.insert(texels_.end(), level.bordered_texels().begin(), level.bordered_texels().end());
    };
    first_level_.push_back(std::int32_t(level_start_.size()));
    int width = srgb.width, height = srgb.height;
    std::vector<glm::vec3> linear(std::size_t(width) * height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) linear[std::size_t(y) * width + x] = srgb8_to_linear(srgb.at(x, y));
    add_level(wrapped(width, height, [&](int x, int y) { return linear[std::size_t(y) * width + x]; }));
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
        add_level(wrapped(width, height, [&](int x, int y) { return linear[std::size_t(y) * width + x]; }));
    }
    level_count_.push_back(std::int32_t(level_start_.size()) - first_level_.back());
    if (texels_.size() > kMaxTexels) throw std::length_error("textures: more texels than 32-bit gathers can index");
    return int(first_level_.size()) - 1;
}

void TextureSet::sample(const int* __restrict texture, const float* __restrict u, const float* __restrict v,
                        const float* __restrict lod, float* __restrict red, float* __restrict green,
                        float* __restrict blue) const {
    if (first_level_.empty()) return;
    // Each loop runs over all lanes, without branches, so that it compiles to vector
    // instructions and gathers. Lanes without a texture sample texture 0 at (0, 0), unused.
    // min and max rather than std::clamp: they vectorise, and max(0, NaN) is 0.
    alignas(64) std::int32_t level[2][kLanes];
    alignas(64) float blend[kLanes], s[kLanes], t[kLanes];
    for (int k = 0; k < kLanes; ++k) {
        const bool textured = texture[k] >= 0;
        const int index = textured ? texture[k] : 0;
        const std::int32_t coarsest = level_count_[index] - 1;
        const float at = std::min(std::max(0.0f, textured ? lod[k] : 0), float(coarsest));
        const std::int32_t finer = std::int32_t(at);
        level[0][k] = first_level_[index] + finer;
        level[1][k] = first_level_[index] + std::min(finer + 1, coarsest);
        blend[k] = at - float(finer);
        // Keep the coordinates small, so that float precision is not lost far from the origin.
        s[k] = textured ? u[k] - std::floor(u[k]) : 0;
        t[k] = textured ? v[k] - std::floor(v[k]) : 0;
    }
    alignas(64) float colour[2][3][kLanes];
    const std::uint32_t* __restrict texels = texels_.data();
    for (int fine_or_coarse = 0; fine_or_coarse < 2; ++fine_or_coarse) {
        const std::int32_t* lane_level = level[fine_or_coarse];
        auto bilinear = [&](auto level_of) {
            for (int k = 0; k < kLanes; ++k) {
                const std::int32_t l = level_of(k);
                const std::int32_t width = level_width_[l], height = level_height_[l];
                float unscaled[3];
                bilinear_lane(texels, level_start_[l], width, height, s[k] * float(width), t[k] * float(height), unscaled);
                for (int c = 0; c < 3; ++c) colour[fine_or_coarse][c][k] = unscaled[c];
            }
        };
        // Mostly all lanes read one level (one texture, footprints alike): then its size and
        // start are read once rather than gathered lane by lane.
        std::int32_t differ = 0;
        for (int k = 0; k < kLanes; ++k) differ |= lane_level[k] ^ lane_level[0];
        if (differ == 0)
            bilinear([l = lane_level[0]](int) { return l; });
        else
            bilinear([lane_level](int k) { return lane_level[k]; });
    }
    for (int k = 0; k < kLanes; ++k) {
        constexpr float kScale = 1 / TexelGrid::kUnit;
        const bool textured = texture[k] >= 0;
        auto trilinear = [&](int c) { return kScale * (colour[0][c][k] + (colour[1][c][k] - colour[0][c][k]) * blend[k]); };
        red[k] = textured ? trilinear(0) : red[k];
        green[k] = textured ? trilinear(1) : green[k];
        blue[k] = textured ? trilinear(2) : blue[k];
    }
}

glm::vec3 TextureSet::sample(int texture, glm::vec2 uv, float lod) const {
    alignas(64) int textures[kLanes];
    alignas(64) float u[kLanes] = {uv.x}, v[kLanes] = {uv.y}, lods[kLanes] = {lod};
    alignas(64) float red[kLanes] = {}, green[kLanes] = {}, blue[kLanes] = {};
    std::fill_n(textures, kLanes, -1);
    textures[0] = texture;
    sample(textures, u, v, lods, red, green, blue);
    return {red[0], green[0], blue[0]};
}

}  // namespace bolyai
