// Filling Embree 16-wide packets: the renderer and the benchmark's bare loop fill theirs the
// same way.
#pragma once

#include <limits>

#include <embree3/rtcore.h>
#include <glm/glm.hpp>

namespace bolyai {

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

// Tracing 16-wide packets: rtcIntersect16 and rtcOccluded16 where Embree has 16-wide kernels
// (AVX-512); elsewhere, with 8-wide ones (AVX2), the packet's two halves one after the other.
// Given a 16-wide packet there, Embree splits it itself, through its general ray-stream path,
// which took 1.25 times as long for primary rays as the halves do, copies included.
void intersect_packet(const int* valid, RTCScene scene, RTCIntersectContext& context, RTCRayHit16& packet);
void occluded_packet(const int* valid, RTCScene scene, RTCIntersectContext& context, RTCRay16& rays);

// That stream path traces every lane whose tnear <= tfar, whatever the valid mask says, and so
// do SSE kernels, which have no 8-wide packets: a lane left out must also be given the empty
// interval [0, -inf], or it is traced again, whatever it last held.
inline void empty_packet_rays(RTCRay16& ray) {
    #pragma omp simd
    for (int lane = 0; lane < 16; ++lane) {
        ray.tnear[lane] = 0;
        ray.tfar[lane] = -std::numeric_limits<float>::infinity();
    }
}

// All sixteen lanes at once from structure-of-arrays origins and directions, in one loop of
// vector stores: Embree reads the packet in vectors, which lane-by-lane stores make wait.
// Lanes outside valid get the empty interval (above).
inline void set_packet_queries(RTCRayHit16& packet, const int* valid, const float* ox, const float* oy, const float* oz,
                               const float* dx, const float* dy, const float* dz, unsigned mask) {
    RTCRay16& ray = packet.ray;
    constexpr float kInfinity = std::numeric_limits<float>::infinity();
    #pragma omp simd
    for (int lane = 0; lane < 16; ++lane) {
        ray.org_x[lane] = ox[lane], ray.org_y[lane] = oy[lane], ray.org_z[lane] = oz[lane];
        ray.dir_x[lane] = dx[lane], ray.dir_y[lane] = dy[lane], ray.dir_z[lane] = dz[lane];
        ray.tnear[lane] = 0;
        ray.tfar[lane] = valid[lane] ? kInfinity : -kInfinity;
        ray.mask[lane] = mask;
        ray.time[lane] = 0;
        ray.flags[lane] = 0;
        ray.id[lane] = unsigned(lane);
        packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
        packet.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
    }
}

}  // namespace bolyai
