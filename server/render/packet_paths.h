// Sixteen light paths followed to their ends together, as the renderer's packets follow theirs.
// The steps most paths take run in a LightPathPacket (space/ray_path.h); each lane the packet hands
// over goes on along a LightPath of its own; and the next segments of both are traced together,
// sixteen lanes at a time, by the caller's find_hits: the renderer finds them in the views beyond
// faces (render/eye_views.h) or with Embree, the tests with Embree.
#pragma once

#include <bit>
#include <cstdint>
#include <optional>
#include <span>

#include <glm/glm.hpp>

#include "space/ray_packet.h"
#include "space/ray_path.h"
#include "space/ray_scene.h"

namespace bolyai {

class PacketPaths {
public:
    static constexpr int kLanes = LightPathPacket::kLanes;

    // Where the paths go, and what they may meet there; all must outlive the paths.
    struct Space {
        const Scene* scene;
        const RayScene* rays;
        const LightPathPacket::Tables* tables;
        int max_portal_crossings;
        std::span<const Avatar> avatars;
        RTCIntersectContext* context;  // for a LightPath that looks beyond the surface it left, alone
        // Where rotating regions turn the paths (SPEC 3.4): the up axis of the viewer's frame, and
        // how closely a path follows its curve. A path inside one traces its chords itself.
        glm::vec3 up{0, 1, 0};
        ChordBound chords{};
    };

    // Every lane's next segment, as LightPath::origin() and velocity() give it: the ray from
    // (ox, oy, oz)[k] along (sx, sy, sz)[k] (t in intended units). Lanes with no segment to trace
    // hold the ray their path started with, well-formed for Embree's narrower kernels, which
    // check every lane (intersect_packet gives them an empty interval).
    struct Segments {
        std::uint32_t lanes = 0;        // the lanes to trace
        std::uint32_t on_own_path = 0;  // of those, the lanes on LightPaths of their own
        alignas(64) int active[kLanes];  // lanes as masks, -1 to trace
        alignas(64) float ox[kLanes], oy[kLanes], oz[kLanes], sx[kLanes], sy[kLanes], sz[kLanes];
        PacketRays rays() const { return {ox, oy, oz, sx, sy, sz}; }
    };

    // Starts the paths of the lanes set from origin, lane k's along the unit direction
    // (dx, dy, dz)[k], in the warped region (-1: none), at scale 1. Other lanes hold no path.
    void start(const Space& space, std::uint32_t lanes, const glm::vec3& origin, const float* dx, const float* dy,
               const float* dz, int warped_region);
    // The same from an eye inside rotating regions: every path is a LightPath from the start.
    void start_turning(const Space& space, std::uint32_t lanes, const glm::vec3& origin, const float* dx, const float* dy,
                       const float* dz, int warped_region, const TurningRegions& turning);
    // Takes each path's step with its current segment's nearest hit in hits, or, where avatar[k]
    // is an avatar (avatars_before the hits; null: none), ends it there at avatar_t[k].
    void step(const PacketHits& hits, const int* avatar, const float* avatar_t);
    // Follows every path to its end: find_hits(const Segments&, PacketHits& hits) replaces hits
    // (the last segments' hits on entry) with the nearest hits of the segments given.
    template <class FindHits>
    void follow(PacketHits& hits, FindHits&& find_hits) {
        Segments segments;
        while (next_segments(segments)) {
            find_hits(static_cast<const Segments&>(segments), hits);
            step_segments(segments, hits);
        }
        if (packet_.ended()) packet_.ends(packet_ends_);
    }

    // Once followed: the lanes whose paths ended in the packet, and those that went on along
    // LightPaths of their own.
    std::uint32_t ended_in_packet() const { return packet_.ended(); }
    std::uint32_t on_own_paths() const { return on_own_paths_; }
    // Where the paths that ended in the packet end, all sixteen lanes' (others': unused).
    const LightPathPacket::Ends& packet_ends() const { return packet_ends_; }
    // f(lane, const PathEnd&) for the lanes of packet_lanes (paths that ended in the packet), then
    // for every lane that went on along a LightPath, each in lane order.
    template <class F>
    void for_each_end(std::uint32_t packet_lanes, F&& f) const {
        for (std::uint32_t lanes = packet_lanes; lanes; lanes &= lanes - 1) f(std::countr_zero(lanes), packet_end(std::countr_zero(lanes)));
        for (std::uint32_t lanes = on_own_paths_; lanes; lanes &= lanes - 1) {
            const int lane = std::countr_zero(lanes);
            f(lane, own_paths_[lane]->end());
        }
    }

private:
    // Whether any path goes on, and if so its segment and every other's; a LightPath inside a
    // rotating region first follows its chords to where it leaves or ends.
    bool next_segments(Segments& segments);
    void step_segments(const Segments& segments, const PacketHits& hits);
    // The step a lane on a LightPath of its own takes with the hit just traced for it.
    void step_own_path(int lane, const PacketHits& hits);
    // The lanes the packet handed over go on along LightPaths of their own, from this same hit.
    void take_over(std::uint32_t handed, const PacketHits& hits);
    // Lane k's end in the packet, as a LightPath's end reads (its apparent distance already at scale).
    PathEnd packet_end(int k) const {
        const LightPathPacket::Ends& ends = packet_ends_;
        PathEnd end;
        end.kind = PathEndKind(ends.kind[k]);
        end.direction = {ends.dx[k], ends.dy[k], ends.dz[k]};
        if (end.kind == PathEndKind::Solid)
            end.geometry = ends.geometry[k], end.primitive = ends.primitive[k], end.u = ends.u[k], end.v = ends.v[k];
        if (end.kind == PathEndKind::Avatar) end.avatar = ends.avatar[k], end.position = {ends.px[k], ends.py[k], ends.pz[k]};
        end.apparent_distance = ends.apparent_distance[k];
        end.intended_distance = ends.intended_distance[k];
        end.portal_crossings = ends.portal_crossings[k];
        return end;
    }

    Space space_{};
    LightPathPacket packet_;
    // Per lane, when the packet has handed it over: emplaced, so that a path is built where it
    // lives rather than copied there.
    std::optional<LightPath> own_paths_[kLanes];
    std::uint32_t on_own_paths_ = 0;
    glm::vec3 origin_{0};
    alignas(64) float dx_[kLanes], dy_[kLanes], dz_[kLanes];  // each lane's start: the ray of lanes with no segment
    LightPathPacket::Ends packet_ends_;
};

}  // namespace bolyai
