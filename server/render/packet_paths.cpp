#include "render/packet_paths.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include "util/lane_select.h"

namespace bolyai {

void PacketPaths::start(const Space& space, std::uint32_t lanes, const glm::vec3& origin, const float* dx, const float* dy,
                        const float* dz, int warped_region) {
    space_ = space;
    on_own_paths_ = 0;
    origin_ = origin;
    std::memcpy(dx_, dx, sizeof dx_), std::memcpy(dy_, dy, sizeof dy_), std::memcpy(dz_, dz, sizeof dz_);
    packet_.clear();
    packet_.start(lanes, origin, dx, dy, dz, warped_region, space.max_portal_crossings, *space.tables);
}

void PacketPaths::start_turning(const Space& space, std::uint32_t lanes, const glm::vec3& origin, const float* dx,
                                const float* dy, const float* dz, int warped_region, const TurningRegions& turning) {
    start(space, 0, origin, dx, dy, dz, warped_region);
    for_each_lane(lanes, [&](int lane) {
        const RayStart ray{origin, {dx[lane], dy[lane], dz[lane]}, warped_region, 1.0f, space.up, turning, space.chords};
        own_paths_[lane].emplace(*space.scene, *space.rays, ray, space.max_portal_crossings, space.avatars);
    });
    on_own_paths_ = lanes;
}

void PacketPaths::step(const PacketHits& hits, const int* avatar, const float* avatar_t) {
    take_over(packet_.advance(hits, *space_.tables, avatar, avatar_t), hits);
}

void PacketPaths::step_own_path(int lane, const PacketHits& hits) {
    LightPath& path = *own_paths_[lane];
    const unsigned geometry = hits.geometry[lane];
    if (geometry != RTC_INVALID_GEOMETRY_ID && path.skips(geometry, hits.primitive[lane]))
        path.advance_single(*space_.context);  // met the surface it left: look beyond it, alone
    else
        path.advance(geometry, hits.primitive[lane], hits.u[lane], hits.v[lane], hits.t[lane]);
}

void PacketPaths::take_over(std::uint32_t handed, const PacketHits& hits) {
    for_each_lane(handed, [&](int lane) {
        PathState state = packet_.state(lane);
        state.up = space_.up, state.chords = space_.chords;
        own_paths_[lane].emplace(*space_.scene, *space_.rays, state, space_.max_portal_crossings, space_.avatars);
        on_own_paths_ |= 1u << lane;
        step_own_path(lane, hits);
    });
}

bool PacketPaths::next_segments(Segments& segments) {
    packet_.segments(origin_, dx_, dy_, dz_, segments.ox, segments.oy, segments.oz, segments.sx, segments.sy, segments.sz);
    std::uint32_t on_own = 0;
    for_each_lane(on_own_paths_, [&](int i) {
        LightPath& path = *own_paths_[i];
        while (path.turning() && !path.done()) path.advance_single(*space_.context);
        if (path.done()) return;
        on_own |= 1u << i;
        const glm::vec3 origin = path.origin(), velocity = path.velocity();
        segments.ox[i] = origin.x, segments.oy[i] = origin.y, segments.oz[i] = origin.z;
        segments.sx[i] = velocity.x, segments.sy[i] = velocity.y, segments.sz[i] = velocity.z;
    });
    segments.on_own_path = on_own;
    segments.lanes = on_own | packet_.active();
    if (!segments.lanes) return false;
    #pragma omp simd
    for (int i = 0; i < kLanes; ++i) segments.active[i] = -int(segments.lanes >> i & 1u);
    return true;
}

void PacketPaths::step_segments(const Segments& segments, const PacketHits& hits) {
    for_each_lane(segments.on_own_path, [&](int lane) { step_own_path(lane, hits); });
    if (!packet_.active()) return;
    if (space_.avatars.empty()) {
        take_over(packet_.advance(hits, *space_.tables), hits);
        return;
    }
    // The avatars each lane's segment meets before its hit.
    alignas(64) float t_max[kLanes], avatar_t[kLanes];
    alignas(64) int avatar[kLanes];
    for (int i = 0; i < kLanes; ++i)
        t_max[i] = hits.geometry[i] == RTC_INVALID_GEOMETRY_ID ? std::numeric_limits<float>::infinity() : hits.t[i];
    avatars_before(space_.avatars, segments.ox, segments.oy, segments.oz, segments.sx, segments.sy, segments.sz, t_max, avatar,
                   avatar_t);
    take_over(packet_.advance(hits, *space_.tables, avatar, avatar_t), hits);
}

}  // namespace bolyai
