// How what a ray met becomes a point to shade (render/shading.h): its position from the
// triangle's own corners, its normal turned towards the viewer (surfaces are two-sided), its
// material, its texture coordinates and footprint in texels, and the light cache's word on its
// shadows; or a point on another viewer's avatar.
#pragma once

#include <vector>

#include <glm/glm.hpp>

#include "render/light_cache.h"
#include "render/shading.h"
#include "render/texture.h"
#include "scene/scene.h"
#include "space/ray_path.h"
#include "space/ray_scene.h"

namespace bolyai {

class ShadingInputs {
public:
    // All must outlive the inputs; the textures are the scene's, in its order.
    ShadingInputs(const Scene& scene, const RayScene& rays, const TextureSet& textures, const LightVisibilityCache& cache);

    bool textured() const { return textured_; }  // some solid has a texture
    bool specular() const { return specular_; }  // some solid's material has a highlight
    bool is_solid(unsigned geometry) const { return geometry < solids_.size() && solids_[geometry].material; }

    // Adds the point of the solid's triangle at barycentric (u, v), met along the unit direction
    // at the apparent distance (the pixel's footprint there: footprint * apparent_distance), as
    // point points.count, from the packet's lane. With cached_shadows, the cache's cell is located.
    template <bool kTextures>
    void add_solid_hit(ShadingPoints& points, int lane, unsigned geometry, unsigned primitive, float u, float v,
                       const glm::vec3& direction, float apparent_distance, float footprint, bool cached_shadows) const;
    // add_solid_hit for all sixteen lanes of a packet (as the first points) when they met one
    // triangle, as most packets do: its data read once, the points filled in vector loops.
    template <bool kTextures>
    void add_triangle_hits(ShadingPoints& points, unsigned geometry, unsigned primitive, const float* u, const float* v,
                           const float* dx, const float* dy, const float* dz, const float* apparent_distance,
                           float footprint, bool cached_shadows) const;
    // A light path's end on the avatar at position, travelling along the unit direction.
    static void add_avatar_hit(ShadingPoints& points, int lane, const glm::vec3& position, const glm::vec3& direction,
                               const Avatar& avatar);
    // Replaces the albedo of textured points by their textures' colours.
    void sample_textures(ShadingPoints& points) const;

private:
    // What shading needs of a solid, one lookup away from its Embree geometry id rather than a
    // chain of them through the scene: a hit costs a few hundred instructions, and this saves tens.
    struct SolidLook {
        const Material* material = nullptr;  // null: not a solid (a portal or a region)
        const glm::vec3* positions = nullptr;
        const glm::uvec3* triangles = nullptr;
        const glm::vec3* normals = nullptr;  // per triangle
        const glm::vec3* vertex_normals = nullptr;  // per vertex, for shading; null: shaded flat
        int texture = -1;                      // in textures_; -1: untextured
        const glm::vec2* uvs = nullptr;       // with a texture
        std::vector<float> texel_density;     // with a texture: texels per unit of length, per triangle
    };
    std::vector<SolidLook> solids_;  // by geometry id
    const TextureSet& textures_;
    const LightVisibilityCache& light_cache_;
    bool textured_ = false, specular_ = false;
};

}  // namespace bolyai
