#include "render/sky.h"

#include <algorithm>
#include <cmath>

#include "image/procedural.h"
#include "image/colour.h"

namespace bolyai {

SkyMap::SkyMap(const Sky& sky) {
    if (sky.kind == SkyKind::Colour) {
        colour_ = sky.colour;
        return;
    }
    uniform_ = false;
    face_size_ = sky.cube_cross.width / 4;
    const int size = face_size_;
    for (const CubeCrossCell& cell : kCubeCrossCells) {
        TexelGrid face(size, size, [&](int x, int y) {
            return srgb8_to_linear(sky.cube_cross.at(cell.column * size + std::clamp(x, 0, size - 1),
                                                     cell.row * size + std::clamp(y, 0, size - 1)));
        });
        texels_.insert(texels_.end(), face.bordered_texels().begin(), face.bordered_texels().end());
    }
}

void SkyMap::lookup(const float* __restrict dx, const float* __restrict dy, const float* __restrict dz,
                    float* __restrict red, float* __restrict green, float* __restrict blue) const {
    if (uniform_) {
        std::fill_n(red, kLanes, colour_.x), std::fill_n(green, kLanes, colour_.y), std::fill_n(blue, kLanes, colour_.z);
        return;
    }
    const std::int32_t size = face_size_, face_texels = (size + 2) * (size + 2);
    const TexelGrid::Texel* __restrict texels = texels_.data();
    for (int k = 0; k < kLanes; ++k) {
        const float direction[3] = {dx[k], dy[k], dz[k]};
        float u, v;
        const std::int32_t face = cube_cross_face(direction, u, v);
        float unscaled[3];
        bilinear_lane(texels, face * face_texels, size, size, u * float(size), v * float(size), unscaled);
        constexpr float kScale = 1 / TexelGrid::kUnit;
        red[k] = unscaled[0] * kScale, green[k] = unscaled[1] * kScale, blue[k] = unscaled[2] * kScale;
    }
}

glm::vec3 SkyMap::lookup(const glm::vec3& direction) const {
    alignas(64) float dx[kLanes] = {direction.x}, dy[kLanes] = {direction.y}, dz[kLanes] = {direction.z};
    alignas(64) float red[kLanes], green[kLanes], blue[kLanes];
    lookup(dx, dy, dz, red, green, blue);
    return {red[0], green[0], blue[0]};
}

}  // namespace bolyai
