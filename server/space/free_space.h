// How far a light path in a rotating region can follow its curve with nothing to meet (SPEC 3.4).
// A grid over the rotating regions holds, per cell, a lower bound on the distance from any point
// of the cell to any surface light meets (solids, portals and every region boundary in the Embree
// scene). A curve no longer than that from a point stays in a ball that no surface enters, so
// its chords there need no ray: only the last ones, near what the path meets, go to Embree.
#pragma once

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "scene/mesh.h"
#include "scene/scene.h"

namespace bolyai {

// The bounds of the scene's rotating regions together (empty if it has none).
Bounds rotating_region_bounds(const Scene& scene);

class FreeSpace {
public:
    FreeSpace() = default;  // nothing known: no clearance anywhere
    // Over the bounds (which must hold the rotating regions whole: their boundaries among the
    // meshes keep a path inside from reaching anything outside the grid unseen).
    FreeSpace(std::span<const TriangleMesh* const> meshes, const Bounds& over);

    // A distance within which no surface lies from the point (0 outside the grid).
    double clearance(const glm::dvec3& point) const;

    // Cells along the grid's longest side: 64^3 cells of four bytes is a megabyte, and a cell of
    // a 600-unit region (scene 8's) some nine units, where chords near the viewer are a few.
    static constexpr int kCellsAlongLongestSide = 128;

private:
    glm::dvec3 min_{0};
    double cell_ = 0;
    glm::ivec3 size_{0};
    std::vector<float> clearance_;  // x fastest
};

}  // namespace bolyai
