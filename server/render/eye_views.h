// A frame's views: the eye's, and those of the virtual eyes its light paths go on from.
//
// A warped region moves a ray along (I + f a a^T) d. Rays from one eye that cross a face of the
// region square to its axis a all cross it at the same t (a.d) (PrimaryVisibility::eye_beyond),
// so that beyond it they go on in straight lines from one virtual eye, at the same t. A portal
// maps points by a similarity x -> k R x + c and directions by R, so rays from an eye E that
// cross it go on as rays from k R E + c along R d, at k times their t. There PrimaryVisibility
// finds their next hits as it finds the primary rays', instead of Embree: a tunnel's inside,
// seen through its mouth, what lies beyond its far end, and what a portal shows.
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "render/primary_visibility.h"
#include "scene/scene.h"
#include "space/ray_packet.h"
#include "space/ray_scene.h"

namespace bolyai {

// A scene's faces that paths can go on beyond from a virtual eye: per warped region, the
// distinct planes of its boundary's triangles square to its axis; per portal, the distinct
// planes of its triangles (in scenes where no warped region bends light: there a portal's exit
// may lie in one, and its paths are LightPath's).
class ViewFaces {
public:
    ViewFaces(const Scene& scene, const RayScene& rays);

private:
    friend class EyeViews;
    struct Face {
        unsigned geometry;  // the region's boundary, or the portal
        int region;         // the region it bounds, or -1 (a portal)
        glm::dvec3 normal;  // unit: the region's axis, or the portal triangles' normal
        double offset;      // the plane normal . x = offset
        double inside;      // a region's: the sign of normal . x - offset inside it
        Similarity map;     // a portal's
        std::vector<glm::dvec3> exit;  // a portal's: its triangles' corners in this plane, mapped
    };
    std::vector<Face> faces_;
    // Per triangle of each geometry (from first_triangle_[geometry]): the face (index into
    // faces_) it lies in, or -1.
    std::vector<int> face_of_, first_triangle_;
    // Per region: its warp (factor 0 where it bends no ray), axis unit.
    std::vector<double> factor_;
    std::vector<glm::dvec3> axis_;
};

class EyeViews {
public:
    // The eye's view (index 0), and the views beyond every square face its rays can cross, and
    // beyond those; none when the eye's view cannot be served.
    void prepare(const PrimaryVisibility& visibility, const ViewFaces& faces, const PrimaryVisibility::Eye& eye,
                 int eye_region);
    // The view, or null where the eye's view cannot be served (then none can).
    const PrimaryVisibility::View* view(int index) const {
        return index < count_ && views_[index].view.serves() ? &views_[index].view : nullptr;
    }
    // Where the view's rays come from: its eye, real or virtual.
    glm::dvec3 eye(int index) const { return views_[index].eye; }
    // The view's t per t of the view it lies beyond (a portal's scale; 1 beyond a region's face).
    float scale(int index) const { return views_[index].scale; }
    // The view the lanes' paths go on in after crossing what hits shows them meeting, from view:
    // when all of them crossed one face. Else -1.
    int beyond(const ViewFaces& faces, int view, const PacketHits& hits, LaneMask lanes) const;

private:
    struct Beyond {
        int face, view;
    };
    struct Seen {
        PrimaryVisibility::View view;
        glm::dvec3 eye;
        float scale;
        int region, depth;
        std::vector<Beyond> next;
    };
    std::vector<Seen> views_;  // kept from frame to frame, with their arrays
    int count_ = 0;
};

}  // namespace bolyai
