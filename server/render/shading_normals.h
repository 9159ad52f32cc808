// Shading normals of meshes that carry them (TriangleMesh::normals): a smooth surface made of
// flat triangles is shaded by the normals of its vertices, interpolated across each triangle.
// Meshes without them are shaded by the geometric normal, and never reach these functions.
#pragma once

#include <cmath>

#include <glm/glm.hpp>

#include "util/lanes.h"

namespace bolyai {

// The unit normal at barycentrics (u, v) of the triangle's vertex normals, on the side of facing,
// the geometric normal on the side the viewer sees (surfaces are two-sided, so seen from behind
// the vertex normals turn round with it). Where the interpolation cancels out, facing.
inline glm::vec3 interpolated_normal(const glm::vec3* vertex_normals, const glm::uvec3& triangle, float u, float v,
                                     const glm::vec3& facing) {
    const glm::vec3 sum = (1 - u - v) * vertex_normals[triangle.x] + u * vertex_normals[triangle.y] + v * vertex_normals[triangle.z];
    const float length = std::sqrt(glm::dot(sum, sum));
    if (!(length > 0)) return facing;
    const glm::vec3 normal = sum / length;
    return glm::dot(normal, facing) < 0 ? -normal : normal;
}

// The same for sixteen lanes of one triangle, in place: nx, ny, nz hold each lane's facing
// geometric normal and receive its shading normal.
void interpolate_normals(const glm::vec3* vertex_normals, const glm::uvec3& triangle, const float* u, const float* v,
                         float* nx, float* ny, float* nz);

}  // namespace bolyai
