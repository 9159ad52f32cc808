// What a ray that leaves the scene sees: a colour or a cube map looked up by direction only.
#pragma once

#include <array>

#include <glm/glm.hpp>

#include "render/texture.h"
#include "scene/scene.h"

namespace bolyai {

class SkyMap {
public:
    explicit SkyMap(const Sky& sky);
    glm::vec3 lookup(const glm::vec3& direction) const;

private:
    bool uniform_ = true;
    glm::vec3 colour_{0};
    // In cube_cross_face order; each bordered by its own edge, so that lookups clamp to the face
    // (the neighbouring cells of the cross are other faces).
    std::array<TexelGrid, 6> faces_;
};

}  // namespace bolyai
