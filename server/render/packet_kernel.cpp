// One packet of 4x4 rays, stage by stage: camera rays, visibility, light paths, the shading
// queue, shading and the sky, the film. Each stage's loops run over all sixteen lanes at once.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "render/packet.h"
#include "render/packet_paths.h"
#include "render/renderer.h"
#include "space/ray_packet.h"
#include "util/lane_select.h"

namespace bolyai {
namespace {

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

float hit_distance(const PacketHits& hits, int lane) {
    return hits.geometry[lane] == RTC_INVALID_GEOMETRY_ID ? std::numeric_limits<float>::infinity() : hits.t[lane];
}

// 6. The film: the packet's colours set (sample 0) or added to the sums of its pixels in the image.
void add_to_film(int width, int height, int bx, int by, int sample, const PacketColours& colours, std::vector<glm::vec3>& sums) {
    const int columns = std::min(kPacketSide, width - bx), rows = std::min(kPacketSide, height - by);
    for (int row = 0; row < rows; ++row) {
        glm::vec3* sum = &sums[std::size_t(by + row) * width + bx];
        const float *red = colours.red + row * kPacketSide, *green = colours.green + row * kPacketSide,
                    *blue = colours.blue + row * kPacketSide;
        if (sample == 0)
            for (int column = 0; column < columns; ++column) sum[column] = {red[column], green[column], blue[column]};
        else
            for (int column = 0; column < columns; ++column) sum[column] += glm::vec3(red[column], green[column], blue[column]);
    }
}

}  // namespace

// Finds a packet's nearest hits in the frame's views where they serve it, the eye's for the
// primary rays and a virtual eye's for paths that all crossed one face of a warped region or a
// portal (render/eye_views.h); else with Embree.
class Renderer::PacketVisibility {
public:
    PacketVisibility(const Renderer& renderer, const Frame& frame, int bx, int by)
        : renderer_(renderer), views_(frame.views), bx_(bx), by_(by), view_(frame.views ? 0 : -1) {
        rtcInitIntersectContext(&coherent_);
        coherent_.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    }
    RTCIntersectContext& context() { return coherent_; }

    void primary(const glm::vec3& eye, const CameraRays& rays, PacketHits& hits);
    // hits: those the segments start from, on entry.
    void segments(const PacketPaths::Segments& segments, PacketHits& hits);

private:
    // The segments' hits in view_, beyond each lane's crossing: false if it cannot serve them.
    bool beyond_face(const PacketPaths::Segments& segments, PacketHits& hits);

    const Renderer& renderer_;
    const EyeViews* views_;
    int bx_, by_;
    int view_;  // the view the packet's paths are seen in (-1: none, Embree traces them)
    alignas(64) float view_t_[kLanes] = {};  // the t of that view's eye at which each lane's segment starts
    RTCIntersectContext coherent_;
};

template <Renderer::KernelFeatures kFeatures>
void Renderer::trace_packet(const Frame& frame, int bx, int by, int sample, std::vector<glm::vec3>& sums) const {
    CameraRays rays;
    generate_camera_rays(frame, bx, by, sample, kFeatures.elements && frame.eye_region >= 0, rays);
    PacketVisibility visibility(*this, frame, bx, by);
    PacketHits hits;
    // From an eye inside a rotating region every path curves from the start (follow_light_paths).
    if (!kFeatures.elements || !frame.turning.count) visibility.primary(frame.origin, rays, hits);
    ShadingQueue queue;
    if constexpr (kFeatures.elements)
        follow_light_paths<kFeatures.textures>(frame, rays, visibility, hits, queue);
    else
        queue_hits<kFeatures.textures>(frame, rays, hits, queue);
    shade<kFeatures>(queue, frame.shading);
    add_to_film(frame.width, frame.height, bx, by, sample, queue.colours, sums);
}

Renderer::PacketKernel Renderer::kernel_for(const KernelFeatures& f) {
    // Every combination, so that each scene gets exactly what it needs.
    using F = KernelFeatures;
    static constexpr PacketKernel kKernels[2][2][2] = {
        {{&Renderer::trace_packet<F{false, false, false}>, &Renderer::trace_packet<F{false, false, true}>},
         {&Renderer::trace_packet<F{false, true, false}>, &Renderer::trace_packet<F{false, true, true}>}},
        {{&Renderer::trace_packet<F{true, false, false}>, &Renderer::trace_packet<F{true, false, true}>},
         {&Renderer::trace_packet<F{true, true, false}>, &Renderer::trace_packet<F{true, true, true}>}},
    };
    return kKernels[f.textures][f.specular][f.elements];
}

// ---- 1. Camera rays -----------------------------------------------------------------------------

void Renderer::generate_camera_rays(const Frame& frame, int bx, int by, int sample, bool warped, CameraRays& rays) const {
    alignas(64) float image_x[kLanes], image_y[kLanes];  // where in the image each ray passes
    rays.all_valid = bx + kPacketSide <= frame.width && by + kPacketSide <= frame.height;
    for (int i = 0; i < kLanes; ++i) {
        int x = bx + i % kPacketSide, y = by + i / kPacketSide;
        rays.valid[i] = x < frame.width && y < frame.height ? -1 : 0;
        glm::vec2 at = sample_position(x, y, sample);
        image_x[i] = float(x) + at.x, image_y[i] = float(y) + at.y;
    }
    const glm::mat3& to_world = frame.to_world;
    #pragma omp simd
    for (int i = 0; i < kLanes; ++i) {
        glm::vec3 c = camera_ray_direction(image_x[i], image_y[i], frame.width, frame.height, frame.tan_half_fov);
        float x = to_world[0].x * c.x + to_world[1].x * c.y + to_world[2].x * c.z;
        float y = to_world[0].y * c.x + to_world[1].y * c.y + to_world[2].y * c.z;
        float z = to_world[0].z * c.x + to_world[1].z * c.y + to_world[2].z * c.z;
        float inverse_length = 1 / std::sqrt(x * x + y * y + z * z);  // as glm::normalize
        rays.dx[i] = x * inverse_length, rays.dy[i] = y * inverse_length, rays.dz[i] = z * inverse_length;
    }
    if (warped) {
        const Warp<float> warp(scene_.regions[frame.eye_region].warped);
        #pragma omp simd
        for (int i = 0; i < kLanes; ++i) {
            warp.apply(rays.dx[i], rays.dy[i], rays.dz[i], rays.vx[i], rays.vy[i], rays.vz[i]);
            float speed = std::sqrt(rays.vx[i] * rays.vx[i] + rays.vy[i] * rays.vy[i] + rays.vz[i] * rays.vz[i]);
            rays.per_world[i] = 1 / speed;
            rays.apparent_per_t[i] = std::min(speed, 1.0f);
        }
    } else {
        #pragma omp simd
        for (int i = 0; i < kLanes; ++i) {
            rays.vx[i] = rays.dx[i], rays.vy[i] = rays.dy[i], rays.vz[i] = rays.dz[i];
            rays.per_world[i] = rays.apparent_per_t[i] = 1;
        }
    }
}

// ---- 2. Visibility ------------------------------------------------------------------------------

void Renderer::PacketVisibility::primary(const glm::vec3& eye, const CameraRays& rays, PacketHits& hits) {
    if (views_ && renderer_.primary_visibility_.intersect(*views_->view(0), bx_, by_, rays.valid, rays.vx, rays.vy, rays.vz, hits))
        return;
    view_ = -1;
    alignas(64) float ox[kLanes], oy[kLanes], oz[kLanes];
    for (int i = 0; i < kLanes; ++i) ox[i] = eye.x, oy[i] = eye.y, oz[i] = eye.z;
    intersect_packet(rays.valid, renderer_.rays_.handle(), coherent_, {ox, oy, oz, rays.vx, rays.vy, rays.vz}, kLightMask, hits);
}

void Renderer::PacketVisibility::segments(const PacketPaths::Segments& segments, PacketHits& hits) {
    view_ = segments.on_own_path || view_ < 0 ? -1 : views_->beyond(renderer_.view_faces_, view_, hits, segments.lanes);
    if (view_ >= 0 && beyond_face(segments, hits)) return;
    view_ = -1;
    intersect_packet(segments.active, renderer_.rays_.handle(), coherent_, segments.rays(), kLightMask, hits);
}

bool Renderer::PacketVisibility::beyond_face(const PacketPaths::Segments& segments, PacketHits& hits) {
    alignas(64) float t_min[kLanes];
    const float scale = views_->scale(view_);
    #pragma omp simd
    for (int i = 0; i < kLanes; ++i) t_min[i] = segments.active[i] ? scale * (view_t_[i] + hits.t[i]) : 0.0f;
    if (!renderer_.primary_visibility_.intersect(*views_->view(view_), bx_, by_, segments.active, segments.sx, segments.sy,
                                                 segments.sz, hits, t_min))
        return false;
    #pragma omp simd
    for (int i = 0; i < kLanes; ++i) hits.t[i] -= t_min[i], view_t_[i] = t_min[i];
    return true;
}

// ---- 3. Light paths and the shading queue -------------------------------------------------------

template <bool kTextures>
void Renderer::queue_hits(const Frame& frame, const CameraRays& rays, const PacketHits& hits, ShadingQueue& queue) const {
    if (rays.all_valid && on_one_triangle(hits.geometry, hits.primitive) && inputs_.is_solid(hits.geometry[0])) {
        inputs_.add_triangle_hits<kTextures>(queue.points, hits.geometry[0], hits.primitive[0], hits.u, hits.v, rays.dx, rays.dy,
                                             rays.dz, hits.t, frame.footprint, frame.cached_shadows);
        return;
    }
    for (int i = 0; i < kLanes; ++i) {
        if (!rays.valid[i]) continue;
        const glm::vec3 direction(rays.dx[i], rays.dy[i], rays.dz[i]);
        if (hits.geometry[i] == RTC_INVALID_GEOMETRY_ID)
            queue.sky.add(i, direction);
        else
            inputs_.add_solid_hit<kTextures>(queue.points, i, hits.geometry[i], hits.primitive[i], hits.u[i], hits.v[i], direction,
                                             hits.t[i], frame.footprint, frame.cached_shadows);
    }
}

template <bool kTextures>
void Renderer::follow_light_paths(const Frame& frame, const CameraRays& rays, PacketVisibility& visibility, PacketHits& hits,
                                  ShadingQueue& queue) const {
    // Per thread, so that packets allocate none.
    thread_local PacketPaths paths;
    const PacketPaths::Space space{&scene_, &rays_, &path_tables_, frame.max_portal_depth, frame.avatars, &visibility.context(),
                                   frame.up, frame.chords};
    if (frame.turning.count) {
        paths.start_turning(space, lane_bits<kLanes>(rays.valid), frame.origin, rays.dx, rays.dy, rays.dz, frame.eye_region,
                            frame.turning);
    } else {
        AvatarsMet met;
        const LaneMask starting = queue_primary_hits<kTextures>(frame, rays, hits, met, queue);
        if (!starting) return;
        paths.start(space, starting, frame.origin, rays.dx, rays.dy, rays.dz, frame.eye_region);
        paths.step(hits, met.any ? met.avatar : nullptr, met.t);
    }
    // Each path's crossings are bounded, so this ends.
    paths.follow(hits, [&](const PacketPaths::Segments& segments, PacketHits& next) { visibility.segments(segments, next); });
    queue_path_ends<kTextures>(frame, paths, queue);
}

template <bool kTextures>
LaneMask Renderer::queue_primary_hits(const Frame& frame, const CameraRays& rays, const PacketHits& hits, AvatarsMet& met,
                                           ShadingQueue& queue) const {
    alignas(64) float t_max[kLanes];
    for (int i = 0; i < kLanes; ++i) t_max[i] = hit_distance(hits, i);
    met.any = !frame.avatars.empty();
    bool meets_none = true;
    if (met.any) {
        avatars_before(frame.avatars, frame.origin, rays.vx, rays.vy, rays.vz, t_max, met.avatar, met.t);
        for (int i = 0; i < kLanes; ++i) meets_none = meets_none && met.avatar[i] < 0;
    } else {
        std::fill_n(met.avatar, kLanes, -1);
    }
    // From an eye inside a warped region, a primary ray that meets a solid before the boundary
    // needs no path: it is a straight warped segment.
    alignas(64) float ux[kLanes], uy[kLanes], uz[kLanes], apparent[kLanes];  // unit directions, apparent distances
    #pragma omp simd
    for (int i = 0; i < kLanes; ++i) {
        ux[i] = rays.vx[i] * rays.per_world[i], uy[i] = rays.vy[i] * rays.per_world[i], uz[i] = rays.vz[i] * rays.per_world[i];
        apparent[i] = t_max[i] * rays.apparent_per_t[i];
    }
    if (rays.all_valid && meets_none && on_one_triangle(hits.geometry, hits.primitive) && inputs_.is_solid(hits.geometry[0])) {
        inputs_.add_triangle_hits<kTextures>(queue.points, hits.geometry[0], hits.primitive[0], hits.u, hits.v, ux, uy, uz,
                                             apparent, frame.footprint, frame.cached_shadows);
        return 0;
    }
    alignas(64) int starts[kLanes], stops[kLanes];
    const int* goes_on = paths_go_on_.data();
    #pragma omp simd
    for (int i = 0; i < kLanes; ++i) {
        // An int index, masked: GCC then gathers with 32-bit indices.
        const int met_geometry = -int(hits.geometry[i] != RTC_INVALID_GEOMETRY_ID);
        starts[i] = rays.valid[i] & (-int(met.avatar[i] >= 0) | (goes_on[int(hits.geometry[i]) & met_geometry] & met_geometry));
        stops[i] = rays.valid[i] & ~starts[i];
    }
    for_each_lane(lane_bits<kLanes>(stops), [&](int i) {
        const glm::vec3 unit(ux[i], uy[i], uz[i]);
        if (hits.geometry[i] == RTC_INVALID_GEOMETRY_ID)
            queue.sky.add(i, unit);
        else
            inputs_.add_solid_hit<kTextures>(queue.points, i, hits.geometry[i], hits.primitive[i], hits.u[i], hits.v[i], unit,
                                             apparent[i], frame.footprint, frame.cached_shadows);
    });
    return lane_bits<kLanes>(starts);
}

template <bool kTextures>
void Renderer::queue_path_ends(const Frame& frame, const PacketPaths& paths, ShadingQueue& queue) const {
    LaneMask ended = paths.ended_in_packet();
    if (ended == kAllLanes && queue.points.count == 0) {
        // Most packets whose paths all went on end on one triangle: its points filled at once.
        const LightPathPacket::Ends& ends = paths.packet_ends();
        bool on_solids = true;
        for (int i = 0; i < kLanes; ++i) on_solids = on_solids && PathEndKind(ends.kind[i]) == PathEndKind::Solid;
        if (on_solids && on_one_triangle(ends.geometry, ends.primitive)) {
            inputs_.add_triangle_hits<kTextures>(queue.points, ends.geometry[0], ends.primitive[0], ends.u, ends.v, ends.dx, ends.dy,
                                                 ends.dz, ends.apparent_distance, frame.footprint, frame.cached_shadows);
            ended = 0;
        }
    }
    paths.for_each_end(ended, [&](int lane, const PathEnd& end) { queue_end<kTextures>(frame, lane, end, queue); });
}

template <bool kTextures>
void Renderer::queue_end(const Frame& frame, int lane, const PathEnd& end, ShadingQueue& queue) const {
    switch (end.kind) {
        case PathEndKind::Solid:
            inputs_.add_solid_hit<kTextures>(queue.points, lane, end.geometry, end.primitive, end.u, end.v, end.direction,
                                             end.apparent_distance * end.scale, frame.footprint, frame.cached_shadows);
            break;
        case PathEndKind::Avatar:  // shaded with the others: its shadow rays in their packets
            ShadingInputs::add_avatar_hit(queue.points, lane, end.position, end.direction, frame.avatars[end.avatar]);
            break;
        case PathEndKind::Sky:
            queue.sky.add(lane, end.direction);
            break;
        case PathEndKind::Exhausted:
            queue.colours.set(lane, scene_.exhausted_colour);
            break;
    }
}

// ---- 4. Shading, 5. the sky ---------------------------------------------------------------------

template <Renderer::KernelFeatures kFeatures>
void Renderer::shade(ShadingQueue& queue, Shading shading) const {
    if (queue.sky.count > 0) look_up_sky(queue.sky, queue.colours);
    ShadingPoints& points = queue.points;
    if (points.count == 0) return;
    points.zero_unused_lanes();
    if constexpr (kFeatures.textures) inputs_.sample_textures(points);
    alignas(64) float red[kLanes], green[kLanes], blue[kLanes];
    shader_.shade<kFeatures.specular>(points, shading, red, green, blue);
    int reordered = points.count ^ kLanes;
    if (reordered == 0) {
        #pragma omp simd reduction(| : reordered)
        for (int k = 0; k < kLanes; ++k) reordered |= points.lane[k] ^ k;
    }
    PacketColours& out = queue.colours;
    if (reordered == 0) {  // a packet on one triangle, say: every lane shaded in its place
        std::memcpy(out.red, red, sizeof red), std::memcpy(out.green, green, sizeof green), std::memcpy(out.blue, blue, sizeof blue);
        return;
    }
    for (int k = 0; k < points.count; ++k) out.set(points.lane[k], {red[k], green[k], blue[k]});
}

void Renderer::look_up_sky(SkyRays& sky, PacketColours& colours) const {
    sky.zero_unused_lanes();
    alignas(64) float red[kLanes], green[kLanes], blue[kLanes];
    sky_.lookup(sky.dx, sky.dy, sky.dz, red, green, blue);
    for (int k = 0; k < sky.count; ++k) colours.set(sky.lane[k], {red[k], green[k], blue[k]});
}

glm::vec3 Renderer::shade_end(const PathEnd& end, float footprint, Shading shading, std::span<const Avatar> avatars,
                              bool cached_shadows) const {
    Frame frame{};
    frame.footprint = footprint, frame.shading = shading, frame.cached_shadows = cached_shadows, frame.avatars = avatars;
    ShadingQueue queue;
    queue_end<true>(frame, 0, end, queue);
    shade<KernelFeatures{true, true, true}>(queue, shading);
    return queue.colours.at(0);
}

}  // namespace bolyai
