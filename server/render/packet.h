// A packet of the renderer: 4x4 pixels, one ray a lane, sixteen lanes traced together through
// the stages of Renderer::trace_packet. What passes between the stages: the camera's rays, the
// avatars they meet, and the queue of what the lanes met, waiting for their colours.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "render/lane_math.h"
#include "render/primary_visibility.h"
#include "render/shading.h"
#include "render/sky.h"
#include "render/texture.h"
#include "space/ray_path.h"
#include "util/lane_select.h"

namespace bolyai {

static_assert(kLanes == kAvatarTestLanes && kLanes == LightPathPacket::kLanes, "light paths are traced a packet at a time");

// Whether all sixteen lanes met one triangle of one geometry.
inline bool on_one_triangle(const unsigned* geometry, const unsigned* primitive) {
    unsigned differ = 0;
    #pragma omp simd reduction(| : differ)
    for (int k = 0; k < kLanes; ++k) differ |= (geometry[k] ^ geometry[0]) | (primitive[k] ^ primitive[0]);
    return differ == 0;
}

// A packet's primary rays. Their velocities are their directions, or, from an eye inside a warped
// region, those warped (t then counts intended distance, as along a light path). per_world is
// 1/|velocity| and apparent_per_t the apparent distance per unit of t (LightPath's cover).
struct CameraRays {
    bool all_valid;  // all sixteen lanes are pixels of the image
    alignas(64) int valid[kLanes];
    alignas(64) float dx[kLanes], dy[kLanes], dz[kLanes];  // unit
    alignas(64) float vx[kLanes], vy[kLanes], vz[kLanes], per_world[kLanes], apparent_per_t[kLanes];
};

// A packet's rays that leave the scene, looked up in the sky together once the packet is traced.
struct SkyRays {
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

// Each valid lane's linear colour, set once, added to the image's sums when the packet is done.
struct PacketColours {
    alignas(64) float red[kLanes], green[kLanes], blue[kLanes];

    void set(int lane, const glm::vec3& colour) { red[lane] = colour.x, green[lane] = colour.y, blue[lane] = colour.z; }
    glm::vec3 at(int lane) const { return {red[lane], green[lane], blue[lane]}; }
};

// The avatars the lanes' rays meet before their hits (avatars_before), or none at all.
struct AvatarsMet {
    bool any;
    alignas(64) int avatar[kLanes];  // -1: none
    alignas(64) float t[kLanes];
};

// What a packet's lanes met, waiting for their colours: points on solids and avatars to shade,
// rays that left the scene to look up in the sky; and the lanes' colours, set at once where they
// are known (a path out of crossings), and by the shading and the sky for the others.
struct ShadingQueue {
    ShadingPoints points;
    SkyRays sky;
    PacketColours colours;
};

}  // namespace bolyai
