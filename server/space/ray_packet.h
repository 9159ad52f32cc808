// Setting one lane of an Embree 16-wide packet: the renderer and the benchmark's bare loop
// fill their packets the same way.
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

inline void set_packet_query(RTCRayHit16& packet, int lane, const glm::vec3& origin, const glm::vec3& direction,
                             unsigned mask) {
    set_packet_ray(packet.ray, lane, origin, direction, std::numeric_limits<float>::infinity(), mask);
    packet.hit.geomID[lane] = RTC_INVALID_GEOMETRY_ID;
    packet.hit.instID[0][lane] = RTC_INVALID_GEOMETRY_ID;
}

}  // namespace bolyai
