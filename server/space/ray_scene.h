// The scene as Embree sees it: one device for the process, one committed Embree scene per
// loaded scene, and a table from Embree geometry IDs back to our objects, portals and the regions
// that bend light.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <embree3/rtcore.h>

#include "scene/scene.h"
#include "space/free_space.h"

namespace bolyai {

// Ray masks: shadow rays see only solids; rays of light also see portals and the boundaries of
// regions that bend them. Regions that act on bodies only (scaling, rotating) are not in the
// Embree scene: bodies meet elements in BodySpace.
enum RayMask : unsigned {
    kSolidMask = 1u,
    kPortalMask = 2u,
    kWarpedRegionMask = 4u,
    kRotatingRegionMask = 8u,
    kLightMask = kSolidMask | kPortalMask | kWarpedRegionMask | kRotatingRegionMask,
};

enum class SurfaceKind : std::uint8_t { Object, Portal, Region };

struct Surface {
    SurfaceKind kind;
    int index;                       // into Scene::objects, portals or regions
    const TriangleMesh* mesh;
    std::vector<glm::vec3> normals;  // per triangle, unit, from the counter-clockwise winding
    // Per triangle, where its stacked triangles start in RayScene's list (one more at the end).
    std::vector<std::uint32_t> first_stacked;
    bool stacked = false;
};

struct SurfaceTriangle {
    unsigned geometry, primitive;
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
    // The portals' and warped regions' triangles that may lie on this one of theirs, where a
    // crossing of it is a crossing of them too (space/coincident.h); none for most.
    std::span<const SurfaceTriangle> stacked_on(unsigned geometry, unsigned primitive) const;
    // Whether any triangle of the geometry has some.
    bool has_stacked(unsigned geometry) const { return surfaces_[geometry].stacked; }
    // Whether the scene has rotating regions, whose boundaries light crosses too (SPEC 3.4).
    bool turns_light() const { return turns_light_; }
    // Where those regions let a curved path go without rays (none if there are no such regions).
    const FreeSpace& free_space() const { return free_space_; }

private:
    unsigned add(const TriangleMesh& mesh, SurfaceKind kind, int index, unsigned mask);
    void find_stacked();

    RTCScene scene_;
    std::vector<Surface> surfaces_;
    std::vector<unsigned> portal_geometry_;  // Embree geometry of each portal
    bool turns_light_ = false;
    FreeSpace free_space_;
    std::vector<SurfaceTriangle> stacked_;
};

}  // namespace bolyai
