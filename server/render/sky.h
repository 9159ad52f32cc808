// What a ray that leaves the scene sees: a colour or a cube map looked up by direction only.
#pragma once

#include <array>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace bolyai {

class SkyMap {
public:
    explicit SkyMap(const Sky& sky);
    glm::vec3 lookup(const glm::vec3& direction) const;

private:
    struct Face {
        int size = 0;
        // Linear RGB, (size + 2)^2: a border of one texel repeats the edge, so that bilinear
        // lookups clamp to the face without a test.
        std::vector<glm::vec3> texels;
    };
    bool uniform_ = true;
    glm::vec3 colour_{0};
    std::array<Face, 6> faces_;  // cube_cross_face order
};

}  // namespace bolyai
