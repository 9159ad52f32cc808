#include "render/renderer.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <optional>
#include <span>

#include <stb_image_resize.h>

#include "render/colour.h"
#include "render/lane_math.h"
#include "render/shading_normals.h"
#include "space/ray_offset.h"
#include "space/ray_packet.h"
#include "space/ray_path.h"
#include "util/lane_select.h"
#include "util/thread_pool.h"

namespace bolyai {
namespace {

constexpr int kPacketSide = 4;  // 4x4 rays: Embree's 16-wide packets
constexpr int kLanes = kPacketSide * kPacketSide;
static_assert(kLanes == kMathLanes && kLanes == kAvatarTestLanes && kLanes == TextureSet::kLanes && kLanes == SkyMap::kLanes &&
              kLanes == LightPathPacket::kLanes && kPacketSide == PrimaryVisibility::kPacketSide);

float triangle_texel_density(const TriangleMesh& mesh, std::size_t t, const TextureSet& textures, int texture) {
    const auto& tri = mesh.triangles[t];
    glm::vec3 e1 = mesh.positions[tri.y] - mesh.positions[tri.x], e2 = mesh.positions[tri.z] - mesh.positions[tri.x];
    glm::vec2 t1 = mesh.uvs[tri.y] - mesh.uvs[tri.x], t2 = mesh.uvs[tri.z] - mesh.uvs[tri.x];
    float world_area = glm::length(glm::cross(e1, e2));
    float texel_area = std::abs(t1.x * t2.y - t1.y * t2.x) * float(textures.width(texture)) * float(textures.height(texture));
    return world_area > 0 ? std::sqrt(texel_area / world_area) : 0;
}

// A small, fast hash for per-pixel sample jitter: deterministic, so renders are repeatable.
float hash_to_unit(std::uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return float(x >> 8) * (1.0f / 16777216.0f);
}

// Where in pixel (x, y) sample s looks: the centre first, then Roberts' R2 sequence shifted by a
// per-pixel hash, which spreads any number of samples evenly, so progressive refinement can add
// samples a few at a time.
glm::vec2 sample_position(int x, int y, int s) {
    if (s == 0) return {0.5f, 0.5f};
    constexpr float kA1 = 0.7548776662466927f, kA2 = 0.5698402909980532f;  // 1/g, 1/g^2 for g^3 = g + 1
    std::uint32_t key = std::uint32_t(y) * 65521u + std::uint32_t(x);
    float u = 0.5f + kA1 * float(s) + hash_to_unit(key * 2u), v = 0.5f + kA2 * float(s) + hash_to_unit(key * 2u + 1u);
    return {u - std::floor(u), v - std::floor(v)};
}

// The average of n pixels' sums of samples each, as sRGB bytes: the table's indices in a loop
// that vectorises, then the lookups.
void write_srgb(const glm::vec3* sums, int n, int samples, std::uint8_t* out) {
    const float scale = 1.0f / float(std::max(1, samples));
    const float* linear = &sums[0].x;
    const std::uint8_t* table = linear_to_srgb8_table().data();
    constexpr int kBatch = 48;  // values per vector loop: a few registers' worth, on the stack
    alignas(64) int index[kBatch];
    for (int first = 0; first < 3 * n; first += kBatch) {
        const int count = std::min(kBatch, 3 * n - first);
        #pragma omp simd
        for (int c = 0; c < count; ++c) index[c] = linear_to_srgb8_index(linear[first + c] * scale);
        for (int c = 0; c < count; ++c) out[first + c] = table[index[c]];
    }
}

}  // namespace


Renderer::Renderer(const Scene& scene)
    : scene_(scene),
      rays_(scene),
      light_cache_(scene, rays_),
      sky_(scene.sky),
      path_tables_(scene, rays_),
      primary_visibility_(rays_),
      view_faces_(scene, rays_) {
    for (const auto& texture : scene.textures) textures_.add(texture.image);
    features_.textures = false;
    features_.specular = false;
    solids_.resize(rays_.geometry_count());
    paths_go_on_.assign(std::max(rays_.geometry_count(), 1u), 0);
    for (unsigned geometry = 0; geometry < rays_.geometry_count(); ++geometry) {
        const Surface& surface = rays_.surface(geometry);
        if (surface.kind != SurfaceKind::Object) paths_go_on_[geometry] = -1;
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
        features_.textures = features_.textures || look.texture >= 0;
        features_.specular = features_.specular || material.ks > 0;
    }
    features_.elements = !scene.portals.empty() ||
                         std::any_of(scene.regions.begin(), scene.regions.end(),
                                     [](const Region& region) { return region.kind == Region::Kind::Warped; });
}

// Up to sixteen surface points waiting to be shaded, one array per quantity. The loops over them
// run over all sixteen lanes, so that each compiles to a few vector instructions: lanes past
// count are zeroed before shading (a zero normal faces no light), and what they compute is never
// used. Left uninitialised until then: most packets fill every lane, and clearing 1.3 kB for
// each of them cost more than shading some.
struct Renderer::ShadingPoints {
    int count = 0;
    int lane[kLanes];  // the packet lane each point came from
    alignas(64) float px[kLanes], py[kLanes], pz[kLanes];  // position, from the triangle's own coordinates
    alignas(64) float nx[kLanes], ny[kLanes], nz[kLanes];  // unit normal on the side the viewer sees
    alignas(64) float vx[kLanes], vy[kLanes], vz[kLanes];  // unit direction back towards the viewer
    alignas(64) float albedo_r[kLanes], albedo_g[kLanes], albedo_b[kLanes];
    // Textured points: where to look, and the pixel's footprint in texels of level 0. The
    // texture (-1: untextured) replaces the albedo in sample_textures, all points at once.
    alignas(64) int texture[kLanes];
    alignas(64) float texture_u[kLanes], texture_v[kLanes], footprint_texels[kLanes];
    alignas(64) float ka[kLanes], kd[kLanes], ks[kLanes], ns[kLanes];
    // Where each point's word on its shadows is in the light cache (no cell: not cached), read
    // into visible and uncertain once all the packet's points are added (read_cached_shadows),
    // unless they are known already (points on a triangle the cache says the same of throughout).
    LightVisibilityCache::Cell cache_cell[kLanes];
    bool shadows_known = false;
    // Lights below LightVisibilityCache::kMaxLights, one bit each: seen for certain, or to be
    // traced. Lights beyond are always traced.
    alignas(64) std::uint8_t visible[kLanes], uncertain[kLanes];

    void read_cached_shadows() {
        if (shadows_known) return;
        for (int k = 0; k < count; ++k) {
            const LightVisibilityCache::Visibility cached = LightVisibilityCache::read(cache_cell[k]);
            visible[k] = cached.visible, uncertain[k] = cached.uncertain;
        }
    }

    void zero_unused_lanes() {
        for (int k = count; k < kLanes; ++k) {
            px[k] = py[k] = pz[k] = nx[k] = ny[k] = nz[k] = vx[k] = vy[k] = vz[k] = 0;
            albedo_r[k] = albedo_g[k] = albedo_b[k] = footprint_texels[k] = ka[k] = kd[k] = ks[k] = ns[k] = 0;
            visible[k] = uncertain[k] = 0;
            texture[k] = -1;
        }
    }
};

// A packet's rays that leave the scene, looked up in the sky together once the packet is traced.
struct Renderer::SkyRays {
    int count = 0;
    int lane[kLanes];
    alignas(64) float dx[kLanes], dy[kLanes], dz[kLanes];

    void add(int packet_lane, const glm::vec3& direction) {
        lane[count] = packet_lane;
        dx[count] = direction.x, dy[count] = direction.y, dz[count] = direction.z;
        ++count;
    }
    // Lanes past count look up the zero vector (the centre of a face), unused.
    void zero_unused_lanes() {
        for (int k = count; k < kLanes; ++k) dx[k] = dy[k] = dz[k] = 0;
    }
};

namespace {

// f(lane) for each lane whose bit is set, lowest first.
template <typename F>
void for_each_lane(std::uint32_t lanes, F f) {
    for (; lanes != 0; lanes &= lanes - 1) f(std::countr_zero(lanes));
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

template <bool kTextures>
void Renderer::add_solid_hit(ShadingPoints& points, int lane, unsigned geometry, unsigned primitive, float u, float v,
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
void Renderer::add_triangle_hits(ShadingPoints& points, unsigned geometry, unsigned primitive, const float* u,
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

namespace {

// Whether all sixteen lanes met one triangle of one geometry.
bool on_one_triangle(const unsigned* geometry, const unsigned* primitive) {
    unsigned differ = 0;
    #pragma omp simd reduction(| : differ)
    for (int k = 0; k < 16; ++k) differ |= (geometry[k] ^ geometry[0]) | (primitive[k] ^ primitive[0]);
    return differ == 0;
}

}  // namespace

void Renderer::sample_textures(ShadingPoints& points) const {
    alignas(64) float level[kLanes];
    mip_levels(points.footprint_texels, level);
    textures_.sample(points.texture, points.texture_u, points.texture_v, level, points.albedo_r, points.albedo_g,
                     points.albedo_b);
}

void Renderer::add_avatar_hit(ShadingPoints& points, int lane, const glm::vec3& position, const glm::vec3& direction,
                              const Avatar& avatar) const {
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

template <bool kSpecular>
void Renderer::shade_points(ShadingPoints& points, Shading shading, float* __restrict red, float* __restrict green,
                            float* __restrict blue) const {
    // Read now, the last moment, for the lines located while the points were added to arrive.
    points.read_cached_shadows();
    const bool phong = shading == Shading::Phong;
    alignas(64) float diffuse_r[kLanes] = {}, diffuse_g[kLanes] = {}, diffuse_b[kLanes] = {};
    alignas(64) float specular_r[kLanes] = {}, specular_g[kLanes] = {}, specular_b[kLanes] = {};
    alignas(64) float n_dot_v[kLanes];
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k)
        n_dot_v[k] = points.nx[k] * points.vx[k] + points.ny[k] * points.vy[k] + points.nz[k] * points.vz[k];
    RTCIntersectContext incoherent;
    rtcInitIntersectContext(&incoherent);
    // Zeroed once: Embree's AVX2 kernels check lanes the valid mask leaves out too.
    RTCRay16 shadows{};

    for (std::size_t l = 0; l < scene_.lights.size(); ++l) {
        const Light& light = scene_.lights[l];
        // Where the light is, and how much of it arrives: sample_light's law, sixteen at a time.
        alignas(64) float tx[kLanes], ty[kLanes], tz[kLanes], distance[kLanes], falloff[kLanes], cosine[kLanes];
        if (light.kind == Light::Kind::Distant) {
            #pragma omp simd
            for (int k = 0; k < kLanes; ++k) {
                tx[k] = -light.direction.x, ty[k] = -light.direction.y, tz[k] = -light.direction.z;
                distance[k] = std::numeric_limits<float>::infinity();
                falloff[k] = 1;
            }
        } else {
            #pragma omp simd
            for (int k = 0; k < kLanes; ++k) {
                float ox = light.position.x - points.px[k], oy = light.position.y - points.py[k], oz = light.position.z - points.pz[k];
                float squared = ox * ox + oy * oy + oz * oz, length = std::sqrt(squared);
                tx[k] = ox / length, ty[k] = oy / length, tz[k] = oz / length;
                distance[k] = length;
                falloff[k] = 1 / (4 * std::numbers::pi_v<float> * squared);
            }
        }
        #pragma omp simd
        for (int k = 0; k < kLanes; ++k) cosine[k] = points.nx[k] * tx[k] + points.ny[k] * ty[k] + points.nz[k] * tz[k];

        // Lit for certain where the cache says so; shadow rays, sixteen at a time, where it is
        // not sure.
        const unsigned cached_bit = l < LightVisibilityCache::kMaxLights ? 1u << l : 0u;
        alignas(64) int lit[kLanes];
        #pragma omp simd
        for (int k = 0; k < kLanes; ++k) lit[k] = -(int(cosine[k] > 0) & int((points.visible[k] & cached_bit) != 0));
        // Lanes past the points' count face no light (their normals are zero). Conditions as
        // ints: GCC vectorises no select on a combination of bools.
        alignas(64) int traced[kLanes];
        const int uncached = int(cached_bit == 0);
        #pragma omp simd
        for (int k = 0; k < kLanes; ++k)
            traced[k] = -(int(cosine[k] > 0) & (int((points.uncertain[k] & cached_bit) != 0) | uncached));
        const std::uint32_t tracing = lane_bits<kLanes>(traced);
        if (tracing) {
            empty_packet_rays(shadows);
            for_each_lane(tracing, [&](int k) {
                // Portal and region surfaces cast no shadows.
                glm::vec3 from = offset_ray_origin({points.px[k], points.py[k], points.pz[k]}, {points.nx[k], points.ny[k], points.nz[k]});
                set_packet_ray(shadows, k, from, {tx[k], ty[k], tz[k]}, distance[k], kSolidMask);
            });
            occluded_packet(traced, rays_.handle(), incoherent, shadows);
            for_each_lane(tracing, [&](int k) { lit[k] = shadows.tfar[k] >= 0 ? -1 : 0; });  // -inf when occluded
        }

        const glm::vec3 power = light.intensity * light.colour;
        #pragma omp simd
        for (int k = 0; k < kLanes; ++k) {
            float weight = lit[k] ? cosine[k] * falloff[k] : 0.0f;
            diffuse_r[k] += weight * power.x, diffuse_g[k] += weight * power.y, diffuse_b[k] += weight * power.z;
        }
        if constexpr (kSpecular) {
            if (!phong) continue;
            // R.V for the mirror direction R = 2 (N.L) N - L of the light about the normal; the
            // power only where the point is lit, has a highlight at all and R.V > 0.
            alignas(64) float r_dot_v[kLanes];
            alignas(64) int highlighted[kLanes];
            #pragma omp simd
            for (int k = 0; k < kLanes; ++k) {
                float t_dot_v = tx[k] * points.vx[k] + ty[k] * points.vy[k] + tz[k] * points.vz[k];
                r_dot_v[k] = 2 * cosine[k] * n_dot_v[k] - t_dot_v;
                highlighted[k] = (lit[k] != 0) & (points.ks[k] > 0) & (r_dot_v[k] > 0) ? -1 : 0;
            }
            int any_highlighted = 0;
            #pragma omp simd reduction(| : any_highlighted)
            for (int k = 0; k < kLanes; ++k) any_highlighted |= highlighted[k];
            if (!any_highlighted) continue;
            alignas(64) float lobe[kLanes];
            highlight_lobes(r_dot_v, points.ns, lobe);
            #pragma omp simd
            for (int k = 0; k < kLanes; ++k) {
                float highlight = highlighted[k] ? lobe[k] * falloff[k] : 0.0f;
                specular_r[k] += highlight * power.x, specular_g[k] += highlight * power.y, specular_b[k] += highlight * power.z;
            }
        }
    }
    const glm::vec3 ambient = scene_.ambient;
    if (!phong) {
        #pragma omp simd
        for (int k = 0; k < kLanes; ++k)
            red[k] = points.albedo_r[k] * diffuse_r[k], green[k] = points.albedo_g[k] * diffuse_g[k],
            blue[k] = points.albedo_b[k] * diffuse_b[k];
    } else {
        #pragma omp simd
        for (int k = 0; k < kLanes; ++k) {
            red[k] = points.kd[k] * points.albedo_r[k] * diffuse_r[k] + points.ka[k] * points.albedo_r[k] * ambient.x;
            green[k] = points.kd[k] * points.albedo_g[k] * diffuse_g[k] + points.ka[k] * points.albedo_g[k] * ambient.y;
            blue[k] = points.kd[k] * points.albedo_b[k] * diffuse_b[k] + points.ka[k] * points.albedo_b[k] * ambient.z;
            if constexpr (kSpecular)
                red[k] += points.ks[k] * specular_r[k], green[k] += points.ks[k] * specular_g[k], blue[k] += points.ks[k] * specular_b[k];
        }
    }
}

glm::vec3 Renderer::shade_end(const PathEnd& end, float footprint, Shading shading, std::span<const Avatar> avatars,
                              bool cached_shadows) const {
    ShadingPoints point;
    switch (end.kind) {
        case PathEnd::Kind::Sky:
            return sky_.lookup(end.direction);
        case PathEnd::Kind::Exhausted:
            return scene_.exhausted_colour;
        case PathEnd::Kind::Avatar:
            add_avatar_hit(point, 0, end.position, end.direction, avatars[end.avatar]);
            break;
        case PathEnd::Kind::Solid:
            add_solid_hit<true>(point, 0, end.geometry, end.primitive, end.u, end.v, end.direction,
                                end.apparent_distance * end.scale, footprint, cached_shadows);
            break;
    }
    point.zero_unused_lanes();
    sample_textures(point);
    alignas(64) float red[kLanes], green[kLanes], blue[kLanes];
    shade_points<true>(point, shading, red, green, blue);
    return {red[0], green[0], blue[0]};
}

glm::vec3 Renderer::trace(const glm::vec3& origin, const glm::vec3& direction, float footprint, Shading shading,
                          int warped_region, int max_portal_depth, std::span<const Avatar> avatars) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    int depth = max_portal_depth < 0 ? scene_.max_portal_depth : max_portal_depth;
    PathEnd end = trace_light_path(scene_, rays_, {origin, direction, warped_region, 1.0f}, depth, context, avatars);
    return shade_end(end, footprint, shading, avatars);
}

Renderer::PacketKernel Renderer::kernel_for(const KernelFeatures& f) const {
    // Every combination, so that each scene gets exactly what it needs.
    static constexpr PacketKernel kKernels[2][2][2] = {
        {{&Renderer::trace_packet<false, false, false>, &Renderer::trace_packet<false, false, true>},
         {&Renderer::trace_packet<false, true, false>, &Renderer::trace_packet<false, true, true>}},
        {{&Renderer::trace_packet<true, false, false>, &Renderer::trace_packet<true, false, true>},
         {&Renderer::trace_packet<true, true, false>, &Renderer::trace_packet<true, true, true>}},
    };
    return kKernels[f.textures][f.specular][f.elements];
}

bool Renderer::render_into(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars,
                           int first_sample, int samples, std::vector<glm::vec3>& sums, Image8& image,
                           const std::atomic<bool>* abandon) const {
    if (traced_size(settings) != glm::ivec2(settings.width, settings.height)) {
        if (!accumulate(camera, settings, avatars, first_sample, samples, sums, abandon)) return false;
        resolve_into(sums, first_sample + samples, settings, image);
        return true;
    }
    // Traced at full size, each strip is written as sRGB as soon as its sums are complete, while
    // they are still in the core's cache, rather than read back from memory in a pass of its own.
    image.width = settings.width, image.height = settings.height, image.channels = 3;
    image.pixels.resize(std::size_t(settings.width) * settings.height * 3);
    return accumulate_strips(camera, settings, avatars, first_sample, samples, sums, abandon, &image);
}

bool Renderer::accumulate(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars,
                          int first_sample, int samples, std::vector<glm::vec3>& sums,
                          const std::atomic<bool>* abandon) const {
    return accumulate_strips(camera, settings, avatars, first_sample, samples, sums, abandon, nullptr);
}

bool Renderer::accumulate_strips(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars,
                                int first_sample, int samples, std::vector<glm::vec3>& sums,
                                const std::atomic<bool>* abandon, Image8* resolved) const {
    const glm::ivec2 size = traced_size(settings);
    const int width = size.x, height = size.y;
    Frame frame;
    frame.width = width;
    frame.height = height;
    frame.tan_half_fov = float(std::tan(glm::radians(camera.fov_deg) / 2));
    frame.footprint = 2 * frame.tan_half_fov / float(height);
    frame.to_world = glm::mat3_cast(glm::quat(camera.orientation));
    frame.origin = glm::vec3(camera.position);
    // A viewer whose eye is inside a warped region sends its primary rays already warped.
    frame.eye_region = warped_region_at(scene_, frame.origin);
    frame.max_portal_depth = settings.max_portal_depth < 0 ? scene_.max_portal_depth : settings.max_portal_depth;
    frame.shading = settings.shading;
    frame.cached_shadows = settings.cached_shadows;
    frame.avatars = avatars;

    KernelFeatures features{true, true, true};
    if (settings.specialised_kernel) {
        features = features_;
        // Avatars have a highlight of their own (add_avatar_hit) and are met only along light paths.
        features.specular = (features.specular || !avatars.empty()) && settings.shading == Shading::Phong;
        features.elements = features.elements || !avatars.empty() || frame.eye_region >= 0;
    }
    const PacketKernel kernel = kernel_for(features);
    thread_local EyeViews views;  // their arrays kept from frame to frame
    if (primary_visibility_.serves()) {
        glm::mat3 warp(1);
        if (frame.eye_region >= 0) {
            const Warp<float> eye_warp(scene_.regions[frame.eye_region].warped);
            for (int axis = 0; axis < 3; ++axis) warp[axis] = eye_warp(warp[axis]);
        }
        views.prepare(primary_visibility_, view_faces_, {frame.origin, frame.to_world, warp, width, height, frame.tan_half_fov},
                      frame.eye_region);
        if (views.view(0)) frame.views = &views;
    }

    sums.resize(std::size_t(width) * height);
    // Sample s of a pixel filters textures over 1/(s+1) of its area: n samples spread evenly
    // cover the pixel in cells of about that size, so the average of many samples converges to
    // the box filter over the pixel instead of blurring the first sample's mip level once more.
    thread_local std::vector<Frame> frames_of_this_thread;  // the pool's threads reach it through sample_frames
    std::vector<Frame>& sample_frames = frames_of_this_thread;
    sample_frames.assign(std::size_t(std::max(0, samples)), frame);
    for (int k = 0; k < samples; ++k) sample_frames[k].footprint = frame.footprint / std::sqrt(float(first_sample + k + 1));
    // A task is a strip of packets across the image. Its rows of pixels are whole, so that
    // writing them as sRGB shares no cache line with the other thread's strips but at the ends:
    // square tiles' rows of 48 bytes did, and the two cores passing those lines back and forth
    // cost more than the pass it saves (1.11 of the render time, scene 1).
    const int strips = (height + kPacketSide - 1) / kPacketSide;
    ThreadPool::shared().parallel_for(std::size_t(strips), [&](std::size_t strip, unsigned) {
        if (abandon && abandon->load(std::memory_order_relaxed)) return;
        const int y0 = int(strip) * kPacketSide, y1 = std::min(y0 + kPacketSide, height);
        for (int bx = 0; bx < width; bx += kPacketSide)
            for (int k = 0; k < samples; ++k) (this->*kernel)(sample_frames[k], bx, y0, first_sample + k, sums);
        if (!resolved) return;
        for (int y = y0; y < y1; ++y) {
            const std::size_t row = std::size_t(y) * width;
            write_srgb(&sums[row], width, first_sample + samples, &resolved->pixels[row * 3]);
        }
    });
    return !(abandon && abandon->load());
}

template <bool kTextures, bool kSpecular, bool kElements>
void Renderer::trace_packet(const Frame& frame, int bx, int by, int sample, std::vector<glm::vec3>& sums) const {
    alignas(64) int valid[kLanes];
    alignas(64) float image_x[kLanes], image_y[kLanes];  // where in the image each ray passes
    const bool all_valid = bx + kPacketSide <= frame.width && by + kPacketSide <= frame.height;
    for (int i = 0; i < kLanes; ++i) {
        int x = bx + i % kPacketSide, y = by + i / kPacketSide;
        valid[i] = x < frame.width && y < frame.height ? -1 : 0;
        glm::vec2 at = sample_position(x, y, sample);
        image_x[i] = float(x) + at.x, image_y[i] = float(y) + at.y;
    }
    alignas(64) float dx[kLanes], dy[kLanes], dz[kLanes];
    const glm::mat3& to_world = frame.to_world;
    #pragma omp simd
    for (int i = 0; i < kLanes; ++i) {
        glm::vec3 c = camera_ray_direction(image_x[i], image_y[i], frame.width, frame.height, frame.tan_half_fov);
        float x = to_world[0].x * c.x + to_world[1].x * c.y + to_world[2].x * c.z;
        float y = to_world[0].y * c.x + to_world[1].y * c.y + to_world[2].y * c.z;
        float z = to_world[0].z * c.x + to_world[1].z * c.y + to_world[2].z * c.z;
        float inverse_length = 1 / std::sqrt(x * x + y * y + z * z);  // as glm::normalize
        dx[i] = x * inverse_length, dy[i] = y * inverse_length, dz[i] = z * inverse_length;
    }
    auto direction = [&](int i) { return glm::vec3(dx[i], dy[i], dz[i]); };
    // The primary rays' velocities: their directions, or, from an eye inside a warped region,
    // those warped (t then counts intended distance, as along a light path). per_world is
    // 1/|velocity| and apparent_per_t the apparent distance per unit of t (LightPath's cover).
    alignas(64) float vx[kLanes], vy[kLanes], vz[kLanes], per_world[kLanes], apparent_per_t[kLanes];
    if (kElements && frame.eye_region >= 0) {
        const Warp<float> warp(scene_.regions[frame.eye_region].warped);
        #pragma omp simd
        for (int i = 0; i < kLanes; ++i) {
            warp.apply(dx[i], dy[i], dz[i], vx[i], vy[i], vz[i]);
            float speed = std::sqrt(vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]);
            per_world[i] = 1 / speed;
            apparent_per_t[i] = std::min(speed, 1.0f);
        }
    } else {
        #pragma omp simd
        for (int i = 0; i < kLanes; ++i) {
            vx[i] = dx[i], vy[i] = dy[i], vz[i] = dz[i];
            per_world[i] = apparent_per_t[i] = 1;
        }
    }
    // Each valid lane's colour, set once, added to the sums when the packet is done.
    alignas(64) float out_r[kLanes], out_g[kLanes], out_b[kLanes];
    auto add = [&](int lane, const glm::vec3& colour) { out_r[lane] = colour.x, out_g[lane] = colour.y, out_b[lane] = colour.z; };
    ShadingPoints points;
    SkyRays sky;

    RTCIntersectContext coherent;
    rtcInitIntersectContext(&coherent);
    coherent.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    PacketHits hits;
    // The view the packet's paths are seen in (-1: none, Embree traces them), and the t of that
    // view's eye at which each lane's segment starts.
    int view = frame.views ? 0 : -1;
    alignas(64) float view_t[kLanes] = {};
    auto intersect_primary = [&] {
        alignas(64) float ox[kLanes], oy[kLanes], oz[kLanes];
        if (frame.views && primary_visibility_.intersect(*frame.views->view(0), bx, by, valid, vx, vy, vz, hits)) return;
        view = -1;
        for (int i = 0; i < kLanes; ++i) ox[i] = frame.origin.x, oy[i] = frame.origin.y, oz[i] = frame.origin.z;
        intersect_packet(valid, rays_.handle(), coherent, {ox, oy, oz, vx, vy, vz}, kLightMask, hits);
    };
    auto is_solid = [&](unsigned geometry) { return geometry < solids_.size() && solids_[geometry].material; };
    auto hit_distance = [&](int i) {
        return hits.geometry[i] == RTC_INVALID_GEOMETRY_ID ? std::numeric_limits<float>::infinity() : hits.t[i];
    };

    if constexpr (!kElements) {
        // Nothing bends light here: a primary ray ends on a solid or in the sky.
        intersect_primary();
        if (all_valid && on_one_triangle(hits.geometry, hits.primitive) && is_solid(hits.geometry[0])) {
            add_triangle_hits<kTextures>(points, hits.geometry[0], hits.primitive[0], hits.u, hits.v, dx, dy,
                                         dz, hits.t, frame.footprint, frame.cached_shadows);
        } else {
            for (int i = 0; i < kLanes; ++i) {
                if (!valid[i]) continue;
                if (hits.geometry[i] == RTC_INVALID_GEOMETRY_ID)
                    sky.add(i, direction(i));
                else
                    add_solid_hit<kTextures>(points, i, hits.geometry[i], hits.primitive[i], hits.u[i],
                                             hits.v[i], direction(i), hits.t[i], frame.footprint,
                                             frame.cached_shadows);
            }
        }
    } else {
        // Lanes whose light path goes on (rays that meet a portal, a region's boundary or an
        // avatar) follow it in packets of their own; where they end on a solid, they join the
        // others for shading. From an eye inside a warped region, a primary ray that meets a
        // solid before the boundary needs no path: it is a straight warped segment.
        // Paths step in the structure-of-arrays packet while they meet solids, avatars, the sky,
        // portals and region boundaries; a lane that meets anything else (the surface it left,
        // say) goes on as a LightPath. Per thread, so that packets allocate none; emplaced, so that a path is built
        // where it lives rather than copied there.
        thread_local LightPathPacket in_packet;
        thread_local std::optional<LightPath> paths[kLanes];
        in_packet.clear();
        std::uint32_t following = 0;  // lanes on a LightPath
        std::uint32_t starting = 0;   // lanes whose paths start in the packet
        // The step a LightPath lane takes with the hit just traced for it.
        auto step = [&](int i) {
            unsigned geometry = hits.geometry[i];
            if (geometry != RTC_INVALID_GEOMETRY_ID && paths[i]->skips(geometry, hits.primitive[i]))
                paths[i]->advance_single(coherent);  // met the surface it left: look beyond it, alone
            else
                paths[i]->advance(geometry, hits.primitive[i], hits.u[i], hits.v[i], hits.t[i]);
        };
        auto take_over = [&](std::uint32_t handed) {
            for_each_lane(handed, [&](int i) {
                paths[i].emplace(scene_, rays_, in_packet.state(i), frame.max_portal_depth, frame.avatars);
                following |= 1u << i;
                step(i);
            });
        };
        intersect_primary();
        alignas(64) float t_max[kLanes];
        alignas(64) int avatar[kLanes];
        alignas(64) float avatar_t[kLanes];
        for (int i = 0; i < kLanes; ++i) t_max[i] = hit_distance(i);
        const bool avatars = !frame.avatars.empty();
        bool meets_none = true;
        if (avatars) {
            avatars_before(frame.avatars, frame.origin, vx, vy, vz, t_max, avatar, avatar_t);
            for (int i = 0; i < kLanes; ++i) meets_none = meets_none && avatar[i] < 0;
        } else {
            std::fill_n(avatar, kLanes, -1);
        }
        const bool one_solid_triangle =
            all_valid && meets_none && on_one_triangle(hits.geometry, hits.primitive) && is_solid(hits.geometry[0]);
        if (one_solid_triangle) {
            alignas(64) float ux[kLanes], uy[kLanes], uz[kLanes], apparent[kLanes];
            #pragma omp simd
            for (int i = 0; i < kLanes; ++i) {
                ux[i] = vx[i] * per_world[i], uy[i] = vy[i] * per_world[i], uz[i] = vz[i] * per_world[i];
                apparent[i] = t_max[i] * apparent_per_t[i];
            }
            add_triangle_hits<kTextures>(points, hits.geometry[0], hits.primitive[0], hits.u, hits.v, ux, uy,
                                         uz, apparent, frame.footprint, frame.cached_shadows);
        }
        if (!one_solid_triangle) {
            alignas(64) int starts[kLanes], stops[kLanes];
            const int* goes_on = paths_go_on_.data();
            #pragma omp simd
            for (int i = 0; i < kLanes; ++i) {
                // An int index, masked: GCC then gathers with 32-bit indices.
                const int met = -int(hits.geometry[i] != RTC_INVALID_GEOMETRY_ID);
                starts[i] = valid[i] & (-int(avatar[i] >= 0) | (goes_on[int(hits.geometry[i]) & met] & met));
                stops[i] = valid[i] & ~starts[i];
            }
            starting = lane_bits<kLanes>(starts);
            for_each_lane(lane_bits<kLanes>(stops), [&](int i) {
                const unsigned geometry = hits.geometry[i];
                const glm::vec3 unit(vx[i] * per_world[i], vy[i] * per_world[i], vz[i] * per_world[i]);
                if (geometry == RTC_INVALID_GEOMETRY_ID)
                    sky.add(i, unit);
                else
                    add_solid_hit<kTextures>(points, i, geometry, hits.primitive[i], hits.u[i], hits.v[i], unit,
                                             t_max[i] * apparent_per_t[i], frame.footprint, frame.cached_shadows);
            });
        }
        // The avatars each lane's segment meets, for the packet: for the primary rays, those above.
        if (starting) {
            in_packet.start(starting, frame.origin, dx, dy, dz, frame.eye_region, frame.max_portal_depth, path_tables_);
            take_over(in_packet.advance(hits, path_tables_, avatars ? avatar : nullptr, avatar_t));
        }
        // Paths that go on (through portals and warped regions) are advanced sixteen at a time;
        // each one's crossings are bounded, so this ends.
        while (true) {
            alignas(64) int active[kLanes];
            alignas(64) float ox[kLanes], oy[kLanes], oz[kLanes], sx[kLanes], sy[kLanes], sz[kLanes];
            // Lanes neither path needs keep their primary ray, well-formed for Embree's narrower
            // kernels, which check every lane (intersect_packet gives them an empty interval).
            in_packet.segments(frame.origin, dx, dy, dz, ox, oy, oz, sx, sy, sz);
            std::uint32_t on_paths = 0;
            for_each_lane(following, [&](int i) {
                if (paths[i]->done()) return;
                on_paths |= 1u << i;
                const glm::vec3 origin = paths[i]->origin(), velocity = paths[i]->velocity();
                ox[i] = origin.x, oy[i] = origin.y, oz[i] = origin.z, sx[i] = velocity.x, sy[i] = velocity.y, sz[i] = velocity.z;
            });
            const std::uint32_t tracing = on_paths | in_packet.active();
            if (!tracing) break;
            #pragma omp simd
            for (int i = 0; i < kLanes; ++i) active[i] = -int(tracing >> i & 1u);
            view = on_paths || view < 0 ? -1 : frame.views->beyond(view_faces_, view, hits, tracing);
            bool seen = false;
            if (view >= 0) {
                alignas(64) float t_min[kLanes];
                const float scale = frame.views->scale(view);
                #pragma omp simd
                for (int i = 0; i < kLanes; ++i) t_min[i] = active[i] ? scale * (view_t[i] + hits.t[i]) : 0.0f;
                seen = primary_visibility_.intersect(*frame.views->view(view), bx, by, active, sx, sy, sz, hits, t_min);
                if (seen) {
                    #pragma omp simd
                    for (int i = 0; i < kLanes; ++i) hits.t[i] -= t_min[i], view_t[i] = t_min[i];
                }
            }
            if (!seen) {
                view = -1;
                intersect_packet(active, rays_.handle(), coherent, {ox, oy, oz, sx, sy, sz}, kLightMask, hits);
            }
            for_each_lane(on_paths, step);
            if (!in_packet.active()) continue;
            if (avatars) {
                for (int i = 0; i < kLanes; ++i) t_max[i] = hit_distance(i);
                avatars_before(frame.avatars, ox, oy, oz, sx, sy, sz, t_max, avatar, avatar_t);
            }
            take_over(in_packet.advance(hits, path_tables_, avatars ? avatar : nullptr, avatar_t));
        }
        if (in_packet.ended()) {
            LightPathPacket::Ends ends;
            in_packet.ends(ends);
            std::uint32_t ended = in_packet.ended();
            bool on_solids = ended == 0xffffu && points.count == 0;
            for (int i = 0; i < kLanes; ++i) on_solids = on_solids && PathEndKind(ends.kind[i]) == PathEndKind::Solid;
            if (on_solids && on_one_triangle(ends.geometry, ends.primitive)) {
                add_triangle_hits<kTextures>(points, ends.geometry[0], ends.primitive[0], ends.u, ends.v, ends.dx, ends.dy,
                                             ends.dz, ends.apparent_distance, frame.footprint, frame.cached_shadows);
                ended = 0;
            }
            for_each_lane(ended, [&](int i) {
                const glm::vec3 end_direction(ends.dx[i], ends.dy[i], ends.dz[i]);
                if (PathEndKind(ends.kind[i]) == PathEndKind::Solid)
                    add_solid_hit<kTextures>(points, i, ends.geometry[i], ends.primitive[i], ends.u[i], ends.v[i], end_direction,
                                             ends.apparent_distance[i], frame.footprint, frame.cached_shadows);
                else if (PathEndKind(ends.kind[i]) == PathEndKind::Avatar)
                    add_avatar_hit(points, i, {ends.px[i], ends.py[i], ends.pz[i]}, end_direction, frame.avatars[ends.avatar[i]]);
                else if (PathEndKind(ends.kind[i]) == PathEndKind::Sky)
                    sky.add(i, end_direction);
                else
                    add(i, scene_.exhausted_colour);
            });
        }
        for_each_lane(following, [&](int i) {
            const PathEnd& end = paths[i]->end();
            if (end.kind == PathEnd::Kind::Solid)
                add_solid_hit<kTextures>(points, i, end.geometry, end.primitive, end.u, end.v, end.direction,
                                         end.apparent_distance * end.scale, frame.footprint, frame.cached_shadows);
            else if (end.kind == PathEnd::Kind::Avatar)  // shaded with the others: its shadow rays in their packets
                add_avatar_hit(points, i, end.position, end.direction, frame.avatars[end.avatar]);
            else if (end.kind == PathEnd::Kind::Sky)
                sky.add(i, end.direction);
            else
                add(i, shade_end(end, frame.footprint, frame.shading, frame.avatars));
        });
    }
    if (sky.count > 0) {
        sky.zero_unused_lanes();
        alignas(64) float red[kLanes], green[kLanes], blue[kLanes];
        sky_.lookup(sky.dx, sky.dy, sky.dz, red, green, blue);
        for (int k = 0; k < sky.count; ++k) add(sky.lane[k], glm::vec3(red[k], green[k], blue[k]));
    }
    if (points.count > 0) {
        points.zero_unused_lanes();
        if constexpr (kTextures) sample_textures(points);
        alignas(64) float red[kLanes], green[kLanes], blue[kLanes];
        shade_points<kSpecular>(points, frame.shading, red, green, blue);
        int reordered = points.count ^ kLanes;
        if (reordered == 0) {
            #pragma omp simd reduction(| : reordered)
            for (int k = 0; k < kLanes; ++k) reordered |= points.lane[k] ^ k;
        }
        if (reordered == 0) {  // a packet on one triangle, say: every lane shaded in its place
            std::memcpy(out_r, red, sizeof red), std::memcpy(out_g, green, sizeof green), std::memcpy(out_b, blue, sizeof blue);
        } else {
            for (int k = 0; k < points.count; ++k) {
                const int lane = points.lane[k];
                out_r[lane] = red[k], out_g[lane] = green[k], out_b[lane] = blue[k];
            }
        }
    }
    const int columns = std::min(kPacketSide, frame.width - bx), rows = std::min(kPacketSide, frame.height - by);
    for (int row = 0; row < rows; ++row) {
        glm::vec3* sum = &sums[std::size_t(by + row) * frame.width + bx];
        const float *red = out_r + row * kPacketSide, *green = out_g + row * kPacketSide, *blue = out_b + row * kPacketSide;
        if (sample == 0)
            for (int column = 0; column < columns; ++column) sum[column] = {red[column], green[column], blue[column]};
        else
            for (int column = 0; column < columns; ++column) sum[column] += glm::vec3(red[column], green[column], blue[column]);
    }
}

glm::ivec2 traced_size(const RenderSettings& settings) {
    auto scaled = [&](int n) { return std::max(1, int(std::lround(n * settings.resolution_scale))); };
    return {scaled(settings.width), scaled(settings.height)};
}

Image8 resolve(const std::vector<glm::vec3>& sums, int samples, const RenderSettings& settings) {
    Image8 image;
    resolve_into(sums, samples, settings, image);
    return image;
}

void resolve_into(const std::vector<glm::vec3>& sums, int samples, const RenderSettings& settings, Image8& image) {
    const glm::ivec2 traced = traced_size(settings);
    thread_local std::vector<glm::vec3> upsampled;
    const std::vector<glm::vec3>* linear = &sums;
    if (traced != glm::ivec2(settings.width, settings.height)) {
        // Averaging commutes with this linear filter, so the sums are resized before dividing.
        // The triangle filter, magnifying, is bilinear interpolation between texel centres.
        upsampled.resize(std::size_t(settings.width) * settings.height);
        stbir_resize_float_generic(&sums[0].x, traced.x, traced.y, 0, &upsampled[0].x, settings.width, settings.height, 0, 3,
                                   STBIR_ALPHA_CHANNEL_NONE, 0, STBIR_EDGE_CLAMP, STBIR_FILTER_TRIANGLE,
                                   STBIR_COLORSPACE_LINEAR, nullptr);
        linear = &upsampled;
    }
    image.width = settings.width, image.height = settings.height, image.channels = 3;
    image.pixels.resize(std::size_t(settings.width) * settings.height * 3);
    const std::size_t width = std::size_t(settings.width);
    ThreadPool::shared().parallel_for(std::size_t(settings.height), [&](std::size_t row, unsigned) {
        write_srgb(&(*linear)[row * width], int(width), samples, &image.pixels[row * width * 3]);
    });
}

Image8 Renderer::render(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars) const {
    thread_local std::vector<glm::vec3> sums;  // kept, so that a frame allocates nothing but its image
    Image8 image;
    render_into(camera, settings, avatars, 0, std::max(1, settings.samples_per_pixel), sums, image);
    return image;
}

}  // namespace bolyai
