// The scene as Embree sees it: one device for the process, one committed Embree scene per
// loaded scene, and a table from Embree geometry IDs back to our objects, portals and the regions
// that bend light.
#pragma once

#include <cstdint>
#include <vector>

#include <embree3/rtcore.h>

#include "scene/scene.h"

namespace bolyai {

// Ray masks: shadow rays see only solids; rays of light also see portals and the boundaries of
// regions that bend them. Regions that act on bodies only (scaling, rotating) are not in the
// Embree scene: bodies meet elements in BodySpace.
enum RayMask : unsigned {
    kSolidMask = 1u,
    kPortalMask = 2u,
    kWarpedRegionMask = 4u,
    kLightMask = kSolidMask | kPortalMask | kWarpedRegionMask,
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
