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
    const int size = sky.cube_cross.width / 4;
    for (int f = 0; f < 6; ++f)
        faces_[f] = TexelGrid(size, size, [&](int x, int y) {
            return srgb8_to_linear(sky.cube_cross.at(kCell[f][0] * size + std::clamp(x, 0, size - 1),
                                                     kCell[f][1] * size + std::clamp(y, 0, size - 1)));
        });
}

glm::vec3 SkyMap::lookup(const glm::vec3& direction) const {
    if (uniform_) return colour_;
    float u, v;
    float d[3] = {direction.x, direction.y, direction.z};
    const TexelGrid& face = faces_[cube_cross_face(d, u, v)];
    const float n = float(face.width());
    return face.bilinear(u * n, v * n);
}

}  // namespace bolyai
