// What a ray that leaves the scene sees: a colour or a cube map looked up by direction only.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "render/texture.h"
#include "scene/scene.h"
#include "util/lanes.h"

namespace bolyai {

class SkyMap {
public:
    explicit SkyMap(const Sky& sky);
    // Lane k's colour for the direction (dx[k], dy[k], dz[k]), sixteen lanes at once in vector
    // loops: a packet's rays that leave the scene are looked up together.
    void lookup(const float* dx, const float* dy, const float* dz, float* red, float* green, float* blue) const;
    // One direction's, through the same loops.
    glm::vec3 lookup(const glm::vec3& direction) const;

private:
    bool uniform_ = true;
    glm::vec3 colour_{0};
    // The six faces in cube_cross_face order, each face_size_ square and bordered by its own
    // edge, so that lookups clamp to the face (the neighbouring cells of the cross are other
    // faces): one after another in one array, from which the lanes gather.
    int face_size_ = 0;
    std::vector<TexelGrid::Texel> texels_;
};

}  // namespace bolyai
