#include "space/ray_packet.h"

#include <algorithm>
#include <cstring>
#include <limits>

#include "space/ray_scene.h"

namespace bolyai {
namespace {

bool traces_16_natively() {
    static const bool native = rtcGetDeviceProperty(embree_device(), RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) != 0 ||
                               rtcGetDeviceProperty(embree_device(), RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED) == 0;
    return native;
}

constexpr int kHalf = kLanes / 2;

template <typename T>
void copy_half(T* to, const T* from) {
    std::memcpy(to, from, kHalf * sizeof(T));
}

void take_half(const RTCRay16& from, int half, RTCRay8& to) {
    const int first = half * kHalf;
    copy_half(to.org_x, from.org_x + first), copy_half(to.org_y, from.org_y + first), copy_half(to.org_z, from.org_z + first);
    copy_half(to.dir_x, from.dir_x + first), copy_half(to.dir_y, from.dir_y + first), copy_half(to.dir_z, from.dir_z + first);
    copy_half(to.tnear, from.tnear + first), copy_half(to.tfar, from.tfar + first), copy_half(to.time, from.time + first);
    copy_half(to.mask, from.mask + first), copy_half(to.id, from.id + first), copy_half(to.flags, from.flags + first);
}

// Lanes first .. first + N - 1 of the rays as Embree's N-wide query; those valid leaves out get
// the empty interval (empty_packet_rays).
template <int N, typename RayHitN>
void set_queries(const int* valid, const PacketRays& rays, int first, unsigned mask, RayHitN& query) {
    constexpr float kInfinity = std::numeric_limits<float>::infinity();
    #pragma omp simd
    for (int k = 0; k < N; ++k) {
        query.ray.org_x[k] = rays.ox[first + k], query.ray.org_y[k] = rays.oy[first + k], query.ray.org_z[k] = rays.oz[first + k];
        query.ray.dir_x[k] = rays.dx[first + k], query.ray.dir_y[k] = rays.dy[first + k], query.ray.dir_z[k] = rays.dz[first + k];
        query.ray.tnear[k] = 0;
        query.ray.tfar[k] = valid[first + k] ? kInfinity : -kInfinity;
        query.ray.mask[k] = mask;
        query.ray.time[k] = 0;
        query.ray.flags[k] = 0;
        query.ray.id[k] = unsigned(k);
        query.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        query.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
    }
}

template <int N, typename RayHitN>
void take_hits(const RayHitN& query, int first, PacketHits& hits) {
    #pragma omp simd
    for (int k = 0; k < N; ++k) {
        hits.geometry[first + k] = query.hit.geomID[k], hits.primitive[first + k] = query.hit.primID[k];
        hits.u[first + k] = query.hit.u[k], hits.v[first + k] = query.hit.v[k], hits.t[first + k] = query.ray.tfar[k];
    }
}

bool half_has_lane(const int* valid, int first) {
    int any = 0;
    for (int k = 0; k < kHalf; ++k) any |= valid[first + k];
    return any != 0;
}

// trace_half(half, its first lane) for each half of the packet that has a lane to trace.
template <typename TraceHalf>
void for_each_live_half(const int* valid, TraceHalf trace_half) {
    for (int half = 0; half < 2; ++half)
        if (half_has_lane(valid, half * kHalf)) trace_half(half, half * kHalf);
}

}  // namespace

void intersect_packet(const int* valid, RTCScene scene, RTCIntersectContext& context, const PacketRays& rays,
                      unsigned mask, PacketHits& hits) {
    if (traces_16_natively()) {
        RTCRayHit16 query;
        set_queries<kLanes>(valid, rays, 0, mask, query);
        rtcIntersect16(valid, scene, &context, &query);
        take_hits<kLanes>(query, 0, hits);
        return;
    }
    for (int half = 0; half < 2; ++half) {
        const int first = half * kHalf;
        if (!half_has_lane(valid, first)) {  // as Embree leaves lanes it was not asked to trace
            std::fill_n(hits.geometry + first, kHalf, RTC_INVALID_GEOMETRY_ID);
            std::fill_n(hits.t + first, kHalf, -std::numeric_limits<float>::infinity());
            continue;
        }
        RTCRayHit8 query;
        set_queries<kHalf>(valid, rays, first, mask, query);
        rtcIntersect8(valid + first, scene, &context, &query);
        take_hits<kHalf>(query, first, hits);
    }
}

void occluded_packet(const int* valid, RTCScene scene, RTCIntersectContext& context, RTCRay16& rays) {
    if (traces_16_natively()) {
        rtcOccluded16(valid, scene, &context, &rays);
        return;
    }
    for_each_live_half(valid, [&](int half, int first) {
        RTCRay8 part;
        take_half(rays, half, part);
        rtcOccluded8(valid + first, scene, &context, &part);
        copy_half(rays.tfar + first, part.tfar);
    });
}

}  // namespace bolyai
