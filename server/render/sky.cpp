#include "render/sky.h"

#include <algorithm>
#include <cmath>

#include "image/procedural.h"
#include "render/colour.h"

namespace bolyai {
namespace {

// Cell (column, row) of each face in the 4x3 cross, in cube_cross_face order:
// left, front (-z), right, back, top, bottom.
constexpr int kCell[6][2] = {{0, 1}, {1, 1}, {2, 1}, {3, 1}, {1, 0}, {1, 2}};

}  // namespace

SkyMap::SkyMap(const Sky& sky) {
    if (sky.kind == SkyKind::Colour) {
        colour_ = sky.colour;
        return;
    }
    uniform_ = false;
    int size = sky.cube_cross.width / 4;
    for (int f = 0; f < 6; ++f) {
        Face& face = faces_[f];
        face.size = size;
        face.texels.resize(std::size_t(size) * size);
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const std::uint8_t* p = sky.cube_cross.at(kCell[f][0] * size + x, kCell[f][1] * size + y);
                face.texels[std::size_t(y) * size + x] =
                    glm::vec3(srgb_to_linear(p[0] / 255.0f), srgb_to_linear(p[1] / 255.0f), srgb_to_linear(p[2] / 255.0f));
            }
    }
}

glm::vec3 SkyMap::lookup(const glm::vec3& direction) const {
    if (uniform_) return colour_;
    float u, v;
    float d[3] = {direction.x, direction.y, direction.z};
    const Face& face = faces_[cube_cross_face(d, u, v)];
    // Bilinear, clamped to the face: neighbouring cells of the cross are other faces.
    int n = face.size;
    float fx = std::clamp(u * n - 0.5f, 0.0f, float(n - 1)), fy = std::clamp(v * n - 0.5f, 0.0f, float(n - 1));
    int x0 = std::min(int(fx), n - 1), y0 = std::min(int(fy), n - 1);
    int x1 = std::min(x0 + 1, n - 1), y1 = std::min(y0 + 1, n - 1);
    float tx = fx - x0, ty = fy - y0;
    auto texel = [&](int x, int y) { return face.texels[std::size_t(y) * n + x]; };
    return glm::mix(glm::mix(texel(x0, y0), texel(x1, y0), tx), glm::mix(texel(x0, y1), texel(x1, y1), tx), ty);
}

}  // namespace bolyai
