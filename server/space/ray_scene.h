// The scene as Embree sees it: one device for the process, one committed Embree scene per
// loaded scene, and a table from Embree geometry IDs back to our objects, portals and regions.
#pragma once

#include <cstdint>
#include <vector>

#include <embree3/rtcore.h>

#include "scene/scene.h"

namespace bolyai {

// Ray masks: shadow rays see only solids; rays of light also see portals and the boundaries of
// regions that bend them; bodies see every surface.
enum RayMask : unsigned {
    kSolidMask = 1u,
    kPortalMask = 2u,
    kWarpedRegionMask = 4u,
    kBodyRegionMask = 8u,  // scaling and rotating regions, which act on bodies only
    kLightMask = kSolidMask | kPortalMask | kWarpedRegionMask,
    kBodyMask = kSolidMask | kPortalMask | kWarpedRegionMask | kBodyRegionMask,
};

enum class SurfaceKind : std::uint8_t { Object, Portal, Region };

struct Surface {
    SurfaceKind kind;
    int index;                       // into Scene::objects, portals or regions
    const TriangleMesh* mesh;
    std::vector<glm::vec3> normals;  // per triangle, unit, from the counter-clockwise winding
};

RTCDevice embree_device();

class RayScene {
public:
    explicit RayScene(const Scene& scene);
    ~RayScene();
    RayScene(const RayScene&) = delete;
    RayScene& operator=(const RayScene&) = delete;

    RTCScene handle() const { return scene_; }
    const Surface& surface(unsigned geometry_id) const { return surfaces_[geometry_id]; }
    unsigned geometry_count() const { return unsigned(surfaces_.size()); }
    unsigned portal_geometry(int portal) const { return portal_geometry_[portal]; }

private:
    unsigned add(const TriangleMesh& mesh, SurfaceKind kind, int index, unsigned mask);

    RTCScene scene_;
    std::vector<Surface> surfaces_;
    std::vector<unsigned> portal_geometry_;  // Embree geometry of each portal
};

}  // namespace bolyai
