#include "bench/ray_budget.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "space/ray_offset.h"
#include "space/ray_packet.h"
#include "util/lanes.h"
#include "util/thread_pool.h"

namespace bolyai {

void trace_bare_rays(const World& world, const Camera& camera, int width, int height) {
    const Scene& scene = world.scene;
    const float tan_half_fov = float(std::tan(glm::radians(camera.fov_deg) / 2));
    const glm::mat3 to_world = glm::mat3_cast(glm::quat(camera.orientation));
    const glm::vec3 origin(camera.position);
    const int blocks_x = (width + kPacketSide - 1) / kPacketSide, blocks_y = (height + kPacketSide - 1) / kPacketSide;
    constexpr int kBlocksPerTask = 16;  // several packets per grab of the shared counter
    const std::size_t tasks = (std::size_t(blocks_x) * blocks_y + kBlocksPerTask - 1) / kBlocksPerTask;
    ThreadPool::shared().parallel_for(tasks, [&](std::size_t task, unsigned) {
        RTCIntersectContext coherent, incoherent;
        rtcInitIntersectContext(&coherent);
        rtcInitIntersectContext(&incoherent);
        coherent.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
        for (std::size_t b = task * kBlocksPerTask; b < std::min((task + 1) * kBlocksPerTask, std::size_t(blocks_x) * blocks_y); ++b) {
            int bx = int(b % blocks_x) * kPacketSide, by = int(b / blocks_x) * kPacketSide;
            alignas(64) int valid[kLanes];
            PacketHits hits;
            alignas(64) float ox[kLanes], oy[kLanes], oz[kLanes], dx[kLanes], dy[kLanes], dz[kLanes];
            for (int i = 0; i < kLanes; ++i) {
                int x = bx + i % kPacketSide, y = by + i / kPacketSide;
                valid[i] = x < width && y < height ? -1 : 0;
                glm::vec3 d = glm::normalize(to_world * camera_ray_direction(x + 0.5f, y + 0.5f, width, height, tan_half_fov));
                ox[i] = origin.x, oy[i] = origin.y, oz[i] = origin.z, dx[i] = d.x, dy[i] = d.y, dz[i] = d.z;
            }
            intersect_packet(valid, world.rays.handle(), coherent, {ox, oy, oz, dx, dy, dz}, kLightMask, hits);
            RTCRay16 shadows{};  // zeroed: Embree's AVX2 kernels check lanes the valid mask leaves out too
            for (const Light& light : scene.lights) {
                alignas(64) int shadow_valid[kLanes];
                empty_packet_rays(shadows);
                for (int i = 0; i < kLanes; ++i) {
                    const bool hit = valid[i] && hits.geometry[i] != RTC_INVALID_GEOMETRY_ID;
                    shadow_valid[i] = hit ? -1 : 0;
                    if (!hit) continue;
                    glm::vec3 p = origin + hits.t[i] * glm::vec3(dx[i], dy[i], dz[i]);
                    glm::vec3 n = world.rays.surface(hits.geometry[i]).normals[hits.primitive[i]];
                    glm::vec3 to_light = light.kind == Light::Kind::Distant ? -light.direction : glm::normalize(light.position - p);
                    float distance = light.kind == Light::Kind::Distant ? std::numeric_limits<float>::infinity()
                                                                        : glm::length(light.position - p);
                    set_packet_ray(shadows, i, offset_ray_origin(p, glm::dot(n, to_light) > 0 ? n : -n), to_light, distance,
                                   kSolidMask);
                }
                occluded_packet(shadow_valid, world.rays.handle(), incoherent, shadows);
            }
        }
    });
}


}  // namespace bolyai
