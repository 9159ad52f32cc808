#include "space/ray_packet.h"

#include <cstring>

#include "space/ray_scene.h"

namespace bolyai {
namespace {

bool traces_16_natively() {
    static const bool native = rtcGetDeviceProperty(embree_device(), RTC_DEVICE_PROPERTY_NATIVE_RAY16_SUPPORTED) != 0 ||
                               rtcGetDeviceProperty(embree_device(), RTC_DEVICE_PROPERTY_NATIVE_RAY8_SUPPORTED) == 0;
    return native;
}

constexpr int kHalf = 8;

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

// trace_half(half, its first lane) for each half of the packet that has a lane to trace.
template <typename TraceHalf>
void for_each_live_half(const int* valid, TraceHalf trace_half) {
    for (int half = 0; half < 2; ++half) {
        int any = 0;
        for (int k = 0; k < kHalf; ++k) any |= valid[half * kHalf + k];
        if (any) trace_half(half, half * kHalf);
    }
}

}  // namespace

void intersect_packet(const int* valid, RTCScene scene, RTCIntersectContext& context, RTCRayHit16& packet) {
    if (traces_16_natively()) {
        rtcIntersect16(valid, scene, &context, &packet);
        return;
    }
    for_each_live_half(valid, [&](int half, int first) {
        RTCRayHit8 part;
        take_half(packet.ray, half, part.ray);
        copy_half(part.hit.geomID, packet.hit.geomID + first);
        copy_half(part.hit.instID[0], packet.hit.instID[0] + first);
        rtcIntersect8(valid + first, scene, &context, &part);
        copy_half(packet.ray.tfar + first, part.ray.tfar);
        copy_half(packet.hit.Ng_x + first, part.hit.Ng_x), copy_half(packet.hit.Ng_y + first, part.hit.Ng_y);
        copy_half(packet.hit.Ng_z + first, part.hit.Ng_z);
        copy_half(packet.hit.u + first, part.hit.u), copy_half(packet.hit.v + first, part.hit.v);
        copy_half(packet.hit.primID + first, part.hit.primID), copy_half(packet.hit.geomID + first, part.hit.geomID);
        copy_half(packet.hit.instID[0] + first, part.hit.instID[0]);
    });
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
