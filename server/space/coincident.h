// Surfaces that lie on one another: a face two regions share, two regions over one box (thesis
// scene 8), a portal on a region's face. A state that crosses one of them at a point crosses all
// of them there, in one defined order (SPEC 3): the region boundaries first, in the scene's order
// of regions, then the portal of lowest index, which takes the state elsewhere. Light paths and
// bodies find what lies on a crossed triangle with the same test.
#pragma once

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"
#include "space/laws.h"
#include "space/sweep.h"

namespace bolyai {

// How far from a crossing point another surface may pass and still be crossed with it: the reach
// of the robust offset a light path leaves a surface by (space/ray_offset.h: 256 float ULPs of
// the point's largest coordinate, and 2^-16 near the origin). A surface nearer than that lies
// behind the path's next origin, where no ray can meet it again; bodies, in double precision,
// use the same reach so that they cross what light crosses.
double coincidence_tolerance(const glm::dvec3& point);

// Whether the triangle passes within the tolerance of the point.
bool passes_through(const Triangle& triangle, const glm::dvec3& point);

// For each triangle of the list, the others that may lie on it: every corner within the
// tolerance of its plane, their bounds overlapping. A crossing point of the first lies on such
// a neighbour where passes_through says so.
std::vector<std::vector<int>> coplanar_neighbours(std::span<const Triangle> triangles);

// Whether a state at the point moving along direction goes on inside the closed mesh: where the
// point lies on its boundary (within the tolerance), by whether it moves against that triangle's
// outward normal, as a crossing decides; elsewhere by the parity test. This is where a portal's
// exit continues when the exit lies on a region's face.
bool inside_beyond(const TriangleMesh& mesh, const glm::dvec3& point, const glm::dvec3& direction);

// The warped region a state at the point moving along direction goes on in, or -1 (regions that
// bend rays do not overlap, so there is at most one).
int warped_region_beyond(const Scene& scene, const glm::dvec3& point, const glm::dvec3& direction);

// The rotating regions a state at the point moving along direction goes on in, by the scene's
// order (those beyond TurningRegions::kMax left out).
TurningRegions rotating_regions_beyond(const Scene& scene, const glm::dvec3& point, const glm::dvec3& direction);

// The order a stack of crossings is applied in: region boundaries before portals, each kind by
// its index in the scene.
struct StackedElement {
    bool portal;
    int index;
    friend bool operator<(const StackedElement& a, const StackedElement& b) {
        return a.portal != b.portal ? !a.portal : a.index < b.index;
    }
    friend bool operator==(const StackedElement&, const StackedElement&) = default;
};

}  // namespace bolyai
