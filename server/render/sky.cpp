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
        const int stride = size + 2;
        face.texels.resize(std::size_t(stride) * stride);
        for (int y = 0; y < stride; ++y)
            for (int x = 0; x < stride; ++x) {
                int inside_x = std::clamp(x - 1, 0, size - 1), inside_y = std::clamp(y - 1, 0, size - 1);
                const std::uint8_t* p = sky.cube_cross.at(kCell[f][0] * size + inside_x, kCell[f][1] * size + inside_y);
                face.texels[std::size_t(y) * stride + x] =
                    glm::vec3(srgb_to_linear(p[0] / 255.0f), srgb_to_linear(p[1] / 255.0f), srgb_to_linear(p[2] / 255.0f));
            }
    }
}

glm::vec3 SkyMap::lookup(const glm::vec3& direction) const {
    if (uniform_) return colour_;
    float u, v;
    float d[3] = {direction.x, direction.y, direction.z};
    const Face& face = faces_[cube_cross_face(d, u, v)];
    // Bilinear, clamped to the face (neighbouring cells of the cross are other faces) by the
    // border: the face's texel i is bordered texel i + 1, whose centre u * n + 0.5 reaches at i + 1.
    const int n = face.size, stride = n + 2;
    float fx = std::min(u * float(n) + 0.5f, float(n) + 0.5f), fy = std::min(v * float(n) + 0.5f, float(n) + 0.5f);
    int x0 = int(fx), y0 = int(fy);
    float tx = fx - float(x0), ty = fy - float(y0);
    const glm::vec3* row = &face.texels[std::size_t(y0) * stride + x0];
    return glm::mix(glm::mix(row[0], row[1], tx), glm::mix(row[stride], row[stride + 1], tx), ty);
}

}  // namespace bolyai
