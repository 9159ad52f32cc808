// The scene as Embree sees it: one device for the process, one committed Embree scene per
// loaded scene, and a table from Embree geometry IDs back to our objects, portals and regions.
#pragma once

#include <cstdint>
#include <vector>

#include <embree3/rtcore.h>

#include "scene/scene.h"

namespace bolyai {

// Ray masks: shadow rays see only solids; primary rays also see element surfaces.
enum RayMask : unsigned {
    kSolidMask = 1u,
    kPortalMask = 2u,
    kRegionMask = 4u,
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

private:
    void add(const TriangleMesh& mesh, SurfaceKind kind, int index, unsigned mask);

    RTCScene scene_;
    std::vector<Surface> surfaces_;
};

}  // namespace bolyai
