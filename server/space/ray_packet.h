// Sixteen rays at a time through Embree: the renderer, the light cache and the benchmark's bare
// loop trace theirs the same way.
#pragma once

#include <limits>

#include <embree3/rtcore.h>
#include <glm/glm.hpp>

#include "util/lanes.h"

namespace bolyai {

static_assert(kLanes == 16, "a packet is traced as one of Embree's RTCRay16");

inline void set_packet_ray(RTCRay16& ray, int lane, const glm::vec3& origin, const glm::vec3& direction, float tfar,
                           unsigned mask) {
    ray.org_x[lane] = origin.x, ray.org_y[lane] = origin.y, ray.org_z[lane] = origin.z;
    ray.dir_x[lane] = direction.x, ray.dir_y[lane] = direction.y, ray.dir_z[lane] = direction.z;
    ray.tnear[lane] = 0;
    ray.tfar[lane] = tfar;
    ray.mask[lane] = mask;
    ray.time[lane] = 0;
    ray.flags[lane] = 0;
    ray.id[lane] = unsigned(lane);
}

// Sixteen rays, lane k's from (ox, oy, oz)[k] along (dx, dy, dz)[k] (t counts lengths of the
// direction), as structure-of-arrays.
struct PacketRays {
    const float *ox, *oy, *oz, *dx, *dy, *dz;
};

// A packet's nearest hits, lane by lane: the geometry met (RTC_INVALID_GEOMETRY_ID: none), its
// triangle, barycentric u and v, and t there (infinity where nothing was met, -infinity in lanes
// left out). Ours rather than Embree's RTCRayHit16, which on AVX2 is traced in two halves: the
// queries are built in those halves and only what the renderer reads comes back.
struct PacketHits {
    alignas(64) unsigned geometry[kLanes], primitive[kLanes];
    alignas(64) float u[kLanes], v[kLanes], t[kLanes];
};

// Tracing 16-wide packets: rtcIntersect16 and rtcOccluded16 where Embree has 16-wide kernels
// (AVX-512); elsewhere, with 8-wide ones (AVX2), the packet's two halves one after the other.
// Given a 16-wide packet there, Embree splits it itself, through its general ray-stream path,
// which took 1.25 times as long for primary rays as the halves do, copies included.
// intersect_packet traces the lanes valid sets (-1) with the ray mask mask.
void intersect_packet(const int* valid, RTCScene scene, RTCIntersectContext& context, const PacketRays& rays,
                      unsigned mask, PacketHits& hits);
void occluded_packet(const int* valid, RTCScene scene, RTCIntersectContext& context, RTCRay16& rays);

// That stream path traces every lane whose tnear <= tfar, whatever the valid mask says, and so
// do SSE kernels, which have no 8-wide packets: a lane left out must also be given the empty
// interval [0, -inf], or it is traced again, whatever it last held.
inline void empty_packet_rays(RTCRay16& ray) {
    #pragma omp simd
    for (int lane = 0; lane < kLanes; ++lane) {
        ray.tnear[lane] = 0;
        ray.tfar[lane] = -std::numeric_limits<float>::infinity();
    }
}

}  // namespace bolyai
