#include "render/shading_inputs.h"

#include <algorithm>
#include <cmath>

#include "render/lane_math.h"
#include "render/shading_normals.h"

namespace bolyai {
namespace {

float triangle_texel_density(const TriangleMesh& mesh, std::size_t t, const TextureSet& textures, int texture) {
    const auto& tri = mesh.triangles[t];
    glm::vec3 e1 = mesh.positions[tri.y] - mesh.positions[tri.x], e2 = mesh.positions[tri.z] - mesh.positions[tri.x];
    glm::vec2 t1 = mesh.uvs[tri.y] - mesh.uvs[tri.x], t2 = mesh.uvs[tri.z] - mesh.uvs[tri.x];
    float world_area = glm::length(glm::cross(e1, e2));
    float texel_area = std::abs(t1.x * t2.y - t1.y * t2.x) * float(textures.width(texture)) * float(textures.height(texture));
    return world_area > 0 ? std::sqrt(texel_area / world_area) : 0;
}

// w a + u b + v c, rounded alike in scalar code and in vector loops (where the compiler would
// otherwise fuse the products differently): a point's last bit decides a shadow ray that grazes
// an occluder's edge.
float barycentric(float w, float u, float v, float a, float b, float c) { return std::fma(v, c, std::fma(u, b, w * a)); }

// A pixel's footprint in texels of level 0, isotropic: its width at this distance, widened by the
// geometric mean of the stretch a slanted view causes along one axis (facing: the cosine between
// view and normal). Grazing views are capped at 1e-3, a widening of about 32, where the coarsest
// levels are reached anyway.
float footprint_texels(float footprint, float apparent_distance, float texel_density, float facing) {
    return footprint * apparent_distance * texel_density / std::sqrt(std::max(std::abs(facing), 1e-3f));
}

}  // namespace

ShadingInputs::ShadingInputs(const Scene& scene, const RayScene& rays, const TextureSet& textures,
                             const LightVisibilityCache& cache)
    : textures_(textures), light_cache_(cache) {
    solids_.resize(rays.geometry_count());
    for (unsigned geometry = 0; geometry < rays.geometry_count(); ++geometry) {
        const Surface& surface = rays.surface(geometry);
        if (surface.kind != SurfaceKind::Object) continue;
        const SceneObject& object = scene.objects[surface.index];
        const Material& material = scene.materials[object.material];
        SolidLook& look = solids_[geometry];
        look.material = &material;
        look.positions = object.mesh.positions.data();
        look.triangles = object.mesh.triangles.data();
        look.normals = surface.normals.data();
        if (!object.mesh.normals.empty()) look.vertex_normals = object.mesh.normals.data();
        if (material.texture >= 0 && !object.mesh.uvs.empty()) {
            look.texture = material.texture;
            look.uvs = object.mesh.uvs.data();
            for (std::size_t t = 0; t < object.mesh.triangles.size(); ++t)
                look.texel_density.push_back(triangle_texel_density(object.mesh, t, textures_, look.texture));
        }
        textured_ = textured_ || look.texture >= 0;
        specular_ = specular_ || material.ks > 0;
    }
}

template <bool kTextures>
void ShadingInputs::add_solid_hit(ShadingPoints& points, int lane, unsigned geometry, unsigned primitive, float u, float v,
                                  const glm::vec3& direction, float apparent_distance, float footprint,
                                  bool cached_shadows) const {
    const SolidLook& look = solids_[geometry];
    const Material& material = *look.material;
    const glm::uvec3 tri = look.triangles[primitive];
    const int k = points.count++;
    points.lane[k] = lane;
    // From the triangle, not origin + t*direction: the offset of shadow rays assumes a hit point
    // accurate to the triangle's own coordinates, which t*direction is not far away.
    const glm::vec3* p = look.positions;
    const float w = 1 - u - v;
    const glm::vec3 position(barycentric(w, u, v, p[tri.x].x, p[tri.y].x, p[tri.z].x),
                             barycentric(w, u, v, p[tri.x].y, p[tri.y].y, p[tri.z].y),
                             barycentric(w, u, v, p[tri.x].z, p[tri.y].z, p[tri.z].z));
    glm::vec3 normal = look.normals[primitive];
    const bool back = glm::dot(normal, direction) > 0;
    if (back) normal = -normal;  // surfaces are two-sided
    points.px[k] = position.x, points.py[k] = position.y, points.pz[k] = position.z;
    const glm::vec3 shading = look.vertex_normals ? interpolated_normal(look.vertex_normals, tri, u, v, normal) : normal;
    points.nx[k] = shading.x, points.ny[k] = shading.y, points.nz[k] = shading.z;
    points.vx[k] = -direction.x, points.vy[k] = -direction.y, points.vz[k] = -direction.z;
    points.ka[k] = material.ka, points.kd[k] = material.kd, points.ks[k] = material.ks, points.ns[k] = material.ns;
    points.cache_cell[k] = cached_shadows ? light_cache_.locate(geometry, primitive, u, v, back) : LightVisibilityCache::Cell{};

    points.albedo_r[k] = material.albedo.x, points.albedo_g[k] = material.albedo.y, points.albedo_b[k] = material.albedo.z;
    points.texture[k] = -1, points.footprint_texels[k] = 0;
    if constexpr (kTextures) {
        if (look.texture >= 0) {
            const glm::vec2* uvs = look.uvs;
            const glm::vec2 uv(barycentric(w, u, v, uvs[tri.x].x, uvs[tri.y].x, uvs[tri.z].x),
                               barycentric(w, u, v, uvs[tri.x].y, uvs[tri.y].y, uvs[tri.z].y));
            points.texture[k] = look.texture;
            points.texture_u[k] = uv.x, points.texture_v[k] = uv.y;
            points.footprint_texels[k] =
                footprint_texels(footprint, apparent_distance, look.texel_density[primitive], glm::dot(normal, direction));
        }
    }
}

template <bool kTextures>
void ShadingInputs::add_triangle_hits(ShadingPoints& points, unsigned geometry, unsigned primitive, const float* u,
                                      const float* v, const float* dx, const float* dy, const float* dz,
                                      const float* apparent_distance, float footprint, bool cached_shadows) const {
    const SolidLook& look = solids_[geometry];
    const Material& material = *look.material;
    const glm::uvec3 tri = look.triangles[primitive];
    const glm::vec3 p0 = look.positions[tri.x], p1 = look.positions[tri.y], p2 = look.positions[tri.z];
    const glm::vec3 front = look.normals[primitive];
    alignas(64) int back[kLanes];
    points.count = kLanes;
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k) {
        points.lane[k] = k;
        const float w = 1 - u[k] - v[k];
        points.px[k] = barycentric(w, u[k], v[k], p0.x, p1.x, p2.x);
        points.py[k] = barycentric(w, u[k], v[k], p0.y, p1.y, p2.y);
        points.pz[k] = barycentric(w, u[k], v[k], p0.z, p1.z, p2.z);
        const float facing = front.x * dx[k] + front.y * dy[k] + front.z * dz[k];
        back[k] = facing > 0 ? -1 : 0;
        const float side = facing > 0 ? -1.0f : 1.0f;  // surfaces are two-sided
        points.nx[k] = side * front.x, points.ny[k] = side * front.y, points.nz[k] = side * front.z;
        points.vx[k] = -dx[k], points.vy[k] = -dy[k], points.vz[k] = -dz[k];
        points.ka[k] = material.ka, points.kd[k] = material.kd, points.ks[k] = material.ks, points.ns[k] = material.ns;
        points.albedo_r[k] = material.albedo.x, points.albedo_g[k] = material.albedo.y, points.albedo_b[k] = material.albedo.z;
        points.texture[k] = -1, points.footprint_texels[k] = 0;
    }
    if (look.vertex_normals) interpolate_normals(look.vertex_normals, tri, u, v, points.nx, points.ny, points.nz);
    LightVisibilityCache::Visibility sides[2];
    if (cached_shadows && light_cache_.uniform(geometry, primitive, sides)) {
        points.shadows_known = true;
        #pragma omp simd
        for (int k = 0; k < kLanes; ++k)
            points.visible[k] = back[k] ? sides[1].visible : sides[0].visible, points.uncertain[k] = 0;
    } else if (cached_shadows)
        light_cache_.locate_on_triangle(geometry, primitive, u, v, back, points.cache_cell);
    else
        std::fill_n(points.cache_cell, kLanes, LightVisibilityCache::Cell{});
    if constexpr (kTextures) {
        if (look.texture < 0) return;
        const glm::vec2 uv0 = look.uvs[tri.x], uv1 = look.uvs[tri.y], uv2 = look.uvs[tri.z];
        const float density = look.texel_density[primitive];
        #pragma omp simd
        for (int k = 0; k < kLanes; ++k) {
            const float w = 1 - u[k] - v[k];
            points.texture[k] = look.texture;
            points.texture_u[k] = barycentric(w, u[k], v[k], uv0.x, uv1.x, uv2.x);
            points.texture_v[k] = barycentric(w, u[k], v[k], uv0.y, uv1.y, uv2.y);
            points.footprint_texels[k] = footprint_texels(footprint, apparent_distance[k], density,
                                                          front.x * dx[k] + front.y * dy[k] + front.z * dz[k]);
        }
    }
}

void ShadingInputs::sample_textures(ShadingPoints& points) const {
    alignas(64) float level[kLanes];
    mip_levels(points.footprint_texels, level);
    textures_.sample(points.texture, points.texture_u, points.texture_v, level, points.albedo_r, points.albedo_g,
                     points.albedo_b);
}

void ShadingInputs::add_avatar_hit(ShadingPoints& points, int lane, const glm::vec3& position, const glm::vec3& direction,
                                   const Avatar& avatar) {
    // A sphere in the viewer's colour, lit by the lights where it stands.
    const int k = points.count++;
    points.lane[k] = lane;
    const glm::vec3 normal = glm::normalize(position - avatar.centre);
    points.px[k] = position.x, points.py[k] = position.y, points.pz[k] = position.z;
    points.nx[k] = normal.x, points.ny[k] = normal.y, points.nz[k] = normal.z;
    points.vx[k] = -direction.x, points.vy[k] = -direction.y, points.vz[k] = -direction.z;
    points.albedo_r[k] = avatar.colour.x, points.albedo_g[k] = avatar.colour.y, points.albedo_b[k] = avatar.colour.z;
    points.ka[k] = 1, points.kd[k] = 0.9f, points.ks[k] = 0.4f, points.ns[k] = 30;
    points.cache_cell[k] = {};  // avatars move: not in the cache
    points.texture[k] = -1, points.footprint_texels[k] = 0;
}

template void ShadingInputs::add_solid_hit<false>(ShadingPoints&, int, unsigned, unsigned, float, float, const glm::vec3&, float,
                                                  float, bool) const;
template void ShadingInputs::add_solid_hit<true>(ShadingPoints&, int, unsigned, unsigned, float, float, const glm::vec3&, float,
                                                 float, bool) const;
template void ShadingInputs::add_triangle_hits<false>(ShadingPoints&, unsigned, unsigned, const float*, const float*, const float*,
                                                      const float*, const float*, const float*, float, bool) const;
template void ShadingInputs::add_triangle_hits<true>(ShadingPoints&, unsigned, unsigned, const float*, const float*, const float*,
                                                     const float*, const float*, const float*, float, bool) const;

}  // namespace bolyai
