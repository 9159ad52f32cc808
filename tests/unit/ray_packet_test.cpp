// Sixteen-wide packets, traced whichever way this machine's Embree kernels take them, against
// the same rays traced one by one.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "scene/mesh.h"
#include "space/ray_packet.h"
#include "space/ray_scene.h"

namespace bolyai {
namespace {

// A room with a pillar in it: rays from inside meet walls, floor, ceiling or the pillar.
Scene room_with_pillar() {
    Scene scene;
    scene.materials.push_back({});
    scene.objects.push_back({"room", make_box({-10, -3, -10}, {10, 3, 10}, {}, Facing::Inward, 0), 0});
    scene.objects.push_back({"pillar", make_box({2, -3, -1}, {3, 3, 1}, {}, Facing::Outward, 0), 0});
    return scene;
}

struct Room {
    Scene scene = room_with_pillar();
    RayScene rays{scene};
    RTCIntersectContext context;
    Room() { rtcInitIntersectContext(&context); }
};

struct Rays {
    alignas(64) int valid[kLanes];
    alignas(64) float ox[kLanes], oy[kLanes], oz[kLanes], dx[kLanes], dy[kLanes], dz[kLanes];
};

// Lanes 3, 7, 8 and 13 left out: in both halves, and all of neither.
Rays scattered_rays(std::mt19937& random) {
    std::uniform_real_distribution<float> sym(-1, 1);
    Rays rays;
    for (int k = 0; k < kLanes; ++k) {
        rays.valid[k] = k == 3 || k == 7 || k == 8 || k == 13 ? 0 : -1;
        rays.ox[k] = 4 * sym(random), rays.oy[k] = sym(random), rays.oz[k] = 4 * sym(random) - 5;
        glm::vec3 d = glm::normalize(glm::vec3(sym(random), sym(random), sym(random)) + glm::vec3(0.01f));
        rays.dx[k] = d.x, rays.dy[k] = d.y, rays.dz[k] = d.z;
    }
    return rays;
}

TEST(RayPacket, PacketsMeetWhatTheirRaysMeetOneByOneAndLeaveLanesOutUntouched) {
    Room room;
    std::mt19937 random(7);
    for (int round = 0; round < 50; ++round) {
        const Rays r = scattered_rays(random);
        PacketHits hits;
        intersect_packet(r.valid, room.rays.handle(), room.context, {r.ox, r.oy, r.oz, r.dx, r.dy, r.dz}, kLightMask, hits);
        for (int k = 0; k < kLanes; ++k) {
            if (!r.valid[k]) {
                EXPECT_EQ(hits.geometry[k], RTC_INVALID_GEOMETRY_ID) << k;
                EXPECT_EQ(hits.t[k], -std::numeric_limits<float>::infinity()) << k;
                continue;
            }
            RTCRayHit single{};
            single.ray.org_x = r.ox[k], single.ray.org_y = r.oy[k], single.ray.org_z = r.oz[k];
            single.ray.dir_x = r.dx[k], single.ray.dir_y = r.dy[k], single.ray.dir_z = r.dz[k];
            single.ray.tfar = std::numeric_limits<float>::infinity();
            single.ray.mask = kLightMask;
            single.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            rtcIntersect1(room.rays.handle(), &room.context, &single);
            ASSERT_NE(single.hit.geomID, RTC_INVALID_GEOMETRY_ID);  // inside a closed room
            EXPECT_EQ(hits.geometry[k], single.hit.geomID) << round << ", lane " << k;
            EXPECT_EQ(hits.primitive[k], single.hit.primID) << round << ", lane " << k;
            // Packet and single-ray kernels round differently, by a few bits.
            EXPECT_NEAR(hits.t[k], single.ray.tfar, 1e-5f * single.ray.tfar) << round << ", lane " << k;
            EXPECT_NEAR(hits.u[k], single.hit.u, 1e-4f) << round << ", lane " << k;
            EXPECT_NEAR(hits.v[k], single.hit.v, 1e-4f) << round << ", lane " << k;
        }
    }
}

TEST(RayPacket, ShadowPacketsAreBlockedWhereTheirRaysAreOneByOne) {
    Room room;
    std::mt19937 random(11);
    int blocked = 0, open = 0;
    for (int round = 0; round < 50; ++round) {
        const Rays r = scattered_rays(random);
        RTCRay16 shadows{};
        empty_packet_rays(shadows);
        const float reach = 6;  // some rays reach the pillar or a wall within it, some do not
        for (int k = 0; k < kLanes; ++k)
            if (r.valid[k]) set_packet_ray(shadows, k, {r.ox[k], r.oy[k], r.oz[k]}, {r.dx[k], r.dy[k], r.dz[k]}, reach, kSolidMask);
        occluded_packet(r.valid, room.rays.handle(), room.context, shadows);
        for (int k = 0; k < kLanes; ++k) {
            if (!r.valid[k]) {
                EXPECT_EQ(shadows.tfar[k], -std::numeric_limits<float>::infinity()) << k;
                continue;
            }
            RTCRay single{};
            single.org_x = r.ox[k], single.org_y = r.oy[k], single.org_z = r.oz[k];
            single.dir_x = r.dx[k], single.dir_y = r.dy[k], single.dir_z = r.dz[k];
            single.tfar = reach;
            single.mask = kSolidMask;
            rtcOccluded1(room.rays.handle(), &room.context, &single);
            const bool single_blocked = single.tfar < 0, packet_blocked = shadows.tfar[k] < 0;  // -inf when occluded
            EXPECT_EQ(packet_blocked, single_blocked) << round << ", lane " << k;
            EXPECT_EQ(shadows.tfar[k], single_blocked ? -std::numeric_limits<float>::infinity() : reach);
            (single_blocked ? blocked : open)++;
        }
    }
    EXPECT_GT(blocked, 50);  // both outcomes are exercised
    EXPECT_GT(open, 50);
}

}  // namespace
}  // namespace bolyai
