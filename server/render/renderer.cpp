#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <span>

#include <stb_image_resize.h>

#include "render/colour.h"
#include "space/ray_offset.h"
#include "space/ray_packet.h"
#include "space/ray_path.h"
#include "util/thread_pool.h"

namespace bolyai {
namespace {

constexpr int kTileSize = 16;  // pixels; a task of 16 packets per grab of the shared counter
constexpr int kPacketSide = 4;  // 4x4 rays: Embree's 16-wide packets

float triangle_texel_density(const TriangleMesh& mesh, std::size_t t, const MipTexture& texture) {
    const auto& tri = mesh.triangles[t];
    glm::vec3 e1 = mesh.positions[tri.y] - mesh.positions[tri.x], e2 = mesh.positions[tri.z] - mesh.positions[tri.x];
    glm::vec2 t1 = mesh.uvs[tri.y] - mesh.uvs[tri.x], t2 = mesh.uvs[tri.z] - mesh.uvs[tri.x];
    float world_area = glm::length(glm::cross(e1, e2));
    float texel_area = std::abs(t1.x * t2.y - t1.y * t2.x) * float(texture.width()) * float(texture.height());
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

}  // namespace

Renderer::Renderer(const Scene& scene) : scene_(scene), rays_(scene), sky_(scene.sky) {
    textures_.reserve(scene.textures.size());
    for (const auto& texture : scene.textures) textures_.emplace_back(texture.image);
    texel_density_.resize(scene.objects.size());
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
        const SceneObject& object = scene.objects[o];
        int texture = scene.materials[object.material].texture;
        if (texture < 0 || object.mesh.uvs.empty()) continue;
        for (std::size_t t = 0; t < object.mesh.triangles.size(); ++t)
            texel_density_[o].push_back(triangle_texel_density(object.mesh, t, textures_[texture]));
    }
}

glm::vec3 Renderer::combine(const Hit& hit, const glm::vec3& direction, float footprint, Shading shading,
                            const LightSample* samples, const bool* visible) const {
    return bolyai::combine(this->shading(), hit, direction, footprint, shading, samples, visible);
}

PathEnd Renderer::light_path(const glm::vec3& origin, const glm::vec3& direction, int warped_region, int max_portal_depth,
                             std::span<const Avatar> avatars) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    int depth = max_portal_depth < 0 ? scene_.max_portal_depth : max_portal_depth;
    return trace_light_path(scene_, rays_, {origin, direction, warped_region, 1.0f}, depth, context, avatars);
}

glm::vec3 Renderer::shade_end(const PathEnd& end, float footprint, Shading shading, std::span<const Avatar> avatars) const {
    return bolyai::shade_end(this->shading(), end, footprint, shading, avatars);
}

glm::vec3 Renderer::trace(const glm::vec3& origin, const glm::vec3& direction, float footprint, Shading shading,
                          int warped_region, int max_portal_depth, std::span<const Avatar> avatars) const {
    return shade_end(light_path(origin, direction, warped_region, max_portal_depth, avatars), footprint, shading, avatars);
}

void Renderer::accumulate(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars,
                          int first_sample, int samples, std::vector<glm::vec3>& sums) const {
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
    frame.settings = &settings;
    frame.avatars = avatars;
    const int tiles_x = (width + kTileSize - 1) / kTileSize, tiles_y = (height + kTileSize - 1) / kTileSize;
    sums.resize(std::size_t(width) * height, glm::vec3(0));

    // Sample s of a pixel filters textures over 1/(s+1) of its area: n samples spread evenly
    // cover the pixel in cells of about that size, so the average of many samples converges to
    // the box filter over the pixel instead of blurring the first sample's mip level once more.
    std::vector<Frame> sample_frames(std::size_t(std::max(0, samples)), frame);
    for (int k = 0; k < samples; ++k) sample_frames[k].footprint = frame.footprint / std::sqrt(float(first_sample + k + 1));
    ThreadPool::shared().parallel_for(std::size_t(tiles_x) * tiles_y, [&](std::size_t tile, unsigned) {
        int x0 = int(tile % tiles_x) * kTileSize, y0 = int(tile / tiles_x) * kTileSize;
        for (int by = y0; by < std::min(y0 + kTileSize, height); by += kPacketSide)
            for (int bx = x0; bx < std::min(x0 + kTileSize, width); bx += kPacketSide)
                for (int k = 0; k < samples; ++k) trace_packet(sample_frames[k], bx, by, first_sample + k, sums);
    });
}

glm::vec3 Renderer::primary_direction(const Frame& frame, int x, int y, int sample) const {
    glm::vec2 at = sample_position(x, y, sample);
    return glm::normalize(frame.to_world * camera_ray_direction(x + at.x, y + at.y, frame.width, frame.height, frame.tan_half_fov));
}

void Renderer::trace_packet(const Frame& frame, int bx, int by, int sample, std::vector<glm::vec3>& sums) const {
    constexpr int kLanes = kPacketSide * kPacketSide;
    const RenderSettings& settings = *frame.settings;
    alignas(64) int valid[kLanes];
    glm::vec3 directions[kLanes];
    for (int i = 0; i < kLanes; ++i) {
        int x = bx + i % kPacketSide, y = by + i / kPacketSide;
        valid[i] = x < frame.width && y < frame.height ? -1 : 0;
        if (valid[i]) directions[i] = primary_direction(frame, x, y, sample);
    }
    auto add = [&](int lane, const glm::vec3& colour) {
        int x = bx + lane % kPacketSide, y = by + lane / kPacketSide;
        sums[std::size_t(y) * frame.width + x] += colour;
    };
    // Lanes whose light path goes on (an eye inside a warped region, rays that meet a portal, a
    // region or an avatar) follow it in packets of their own; where they end on a solid, they
    // join the others for shading.
    Hit hits[kLanes];
    glm::vec3 shading_directions[kLanes];
    int shaded[kLanes], shaded_count = 0;
    auto finish = [&](int lane, const PathEnd& end) {
        if (end.kind != PathEnd::Kind::Solid) {
            add(lane, shade_end(end, frame.footprint, settings.shading, frame.avatars));
            return;
        }
        hits[lane] = surface_hit(rays_.surface(end.geometry), end.primitive, end.u, end.v, end.direction,
                                 end.apparent_distance * end.scale);
        shading_directions[lane] = end.direction;
        shaded[shaded_count++] = lane;
    };
    // Constructed only for the lanes that need one: most packets need none.
    std::optional<LightPath> paths[kLanes];
    auto follow = [&](int lane) {
        paths[lane].emplace(scene_, rays_, RayStart{frame.origin, directions[lane], frame.eye_region, 1.0f},
                            settings.max_portal_depth < 0 ? scene_.max_portal_depth : settings.max_portal_depth,
                            frame.avatars);
    };
    if (scene_.lights.size() > kMaxPacketLights) {
        for (int i = 0; i < kLanes; ++i)
            if (valid[i]) add(i, trace(frame.origin, directions[i], frame.footprint, settings.shading, frame.eye_region,
                                       settings.max_portal_depth, frame.avatars));
        return;
    }
    auto fill_packet = [&](RTCRayHit16& packet, const int* active, auto origin_of, auto direction_of) {
        for (int i = 0; i < kLanes; ++i)
            if (active[i]) set_packet_query(packet, i, origin_of(i), direction_of(i), kLightMask);
    };
    RTCIntersectContext coherent;
    rtcInitIntersectContext(&coherent);
    coherent.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    RTCRayHit16 packet;
    if (frame.eye_region >= 0) {
        for (int i = 0; i < kLanes; ++i)
            if (valid[i]) follow(i);
    } else {
        fill_packet(packet, valid, [&](int) { return frame.origin; }, [&](int i) { return directions[i]; });
        rtcIntersect16(valid, rays_.handle(), &coherent, &packet);
        for (int i = 0; i < kLanes; ++i) {
            if (!valid[i]) continue;
            unsigned geometry = packet.hit.geomID[i];
            float t = geometry == RTC_INVALID_GEOMETRY_ID ? std::numeric_limits<float>::infinity() : packet.ray.tfar[i];
            bool simple = frame.avatars.empty() || !avatar_before(frame.avatars, frame.origin, directions[i], t);
            if (simple && geometry == RTC_INVALID_GEOMETRY_ID) {
                add(i, sky_.lookup(directions[i]));
            } else if (simple && rays_.surface(geometry).kind == SurfaceKind::Object) {
                hits[i] = surface_hit(rays_.surface(geometry), packet.hit.primID[i], packet.hit.u[i], packet.hit.v[i],
                                      directions[i], t);
                shading_directions[i] = directions[i];
                shaded[shaded_count++] = i;
            } else {
                follow(i);  // its first segment is the primary ray just traced
                paths[i]->advance(geometry, packet.hit.primID[i], packet.hit.u[i], packet.hit.v[i], t);
            }
        }
    }
    // Paths that go on (through portals and warped regions) are advanced sixteen at a time;
    // each one's crossings are bounded, so this ends.
    for (;;) {
        alignas(64) int active[kLanes];
        bool any = false;
        for (int i = 0; i < kLanes; ++i) {
            active[i] = paths[i] && !paths[i]->done() ? -1 : 0;
            any = any || active[i];
        }
        if (!any) break;
        fill_packet(packet, active, [&](int i) { return paths[i]->origin(); }, [&](int i) { return paths[i]->velocity(); });
        rtcIntersect16(active, rays_.handle(), &coherent, &packet);
        for (int i = 0; i < kLanes; ++i) {
            if (!active[i]) continue;
            unsigned geometry = packet.hit.geomID[i];
            if (geometry != RTC_INVALID_GEOMETRY_ID && paths[i]->skips(geometry, packet.hit.primID[i])) {
                paths[i]->advance_single(coherent);  // met the surface it left: look beyond it, alone
            } else {
                paths[i]->advance(geometry, packet.hit.primID[i], packet.hit.u[i], packet.hit.v[i], packet.ray.tfar[i]);
            }
        }
    }
    for (int i = 0; i < kLanes; ++i)
        if (paths[i]) finish(i, paths[i]->end());
    if (shaded_count == 0) return;

    // Shadow rays, sixteen at a time per light.
    LightSample light_samples[kLanes][kMaxPacketLights];
    bool visible[kLanes][kMaxPacketLights];
    RTCIntersectContext incoherent;
    rtcInitIntersectContext(&incoherent);
    for (std::size_t l = 0; l < scene_.lights.size(); ++l) {
        alignas(64) int shadow_valid[kLanes] = {};
        RTCRay16 shadows;
        for (int k = 0; k < shaded_count; ++k) {
            int i = shaded[k];
            LightSample& ls = light_samples[i][l];
            ls = sample_light(scene_.lights[l], hits[i].position, hits[i].normal);
            visible[i][l] = ls.cosine > 0;
            if (!visible[i][l]) continue;
            shadow_valid[i] = -1;
            // Portal and region surfaces cast no shadows.
            set_packet_ray(shadows, i, offset_ray_origin(hits[i].position, hits[i].normal), ls.to_light, ls.distance, kSolidMask);
        }
        rtcOccluded16(shadow_valid, rays_.handle(), &incoherent, &shadows);
        for (int k = 0; k < shaded_count; ++k) {
            int i = shaded[k];
            if (shadow_valid[i]) visible[i][l] = shadows.tfar[i] >= 0;  // -inf when occluded
        }
    }
    for (int k = 0; k < shaded_count; ++k) {
        int i = shaded[k];
        add(i, combine(hits[i], shading_directions[i], frame.footprint, settings.shading, light_samples[i], visible[i]));
    }
}

Renderer::Hit Renderer::surface_hit(const Surface& surface, unsigned primitive, float u, float v,
                                    const glm::vec3& direction, float apparent_distance) const {
    return surface_point(shading(), surface, primitive, u, v, direction, apparent_distance);
}

glm::ivec2 traced_size(const RenderSettings& settings) {
    auto scaled = [&](int n) { return std::max(1, int(std::lround(n * settings.resolution_scale))); };
    return {scaled(settings.width), scaled(settings.height)};
}

Image8 resolve(const std::vector<glm::vec3>& sums, int samples, const RenderSettings& settings) {
    const glm::ivec2 traced = traced_size(settings);
    std::vector<glm::vec3> upsampled;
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
    Image8 image(settings.width, settings.height, 3);
    const float scale = 1.0f / float(std::max(1, samples));
    for (std::size_t p = 0; p < linear->size(); ++p) {
        glm::vec3 colour = (*linear)[p] * scale;
        std::uint8_t* out = &image.pixels[p * 3];
        out[0] = linear_to_srgb8(colour.x), out[1] = linear_to_srgb8(colour.y), out[2] = linear_to_srgb8(colour.z);
    }
    return image;
}

Image8 Renderer::render(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars) const {
    std::vector<glm::vec3> sums;
    int samples = std::max(1, settings.samples_per_pixel);
    accumulate(camera, settings, avatars, 0, samples, sums);
    return resolve(sums, samples, settings);
}

}  // namespace bolyai
