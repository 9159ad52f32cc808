// Mesh sources of the scene format (OBJ files, boxes, quads) and the checks a mesh must pass.
#pragma once

#include <array>
#include <filesystem>
#include <limits>
#include <string>

#include <glm/glm.hpp>

#include "scene/scene.h"
#include "util/expected.h"

namespace bolyai {

enum class Facing { Outward, Inward };

struct BoxFaces {
    // Indexed -x, +x, -y, +y, -z, +z.
    std::array<bool, 6> present{true, true, true, true, true, true};
};

// Six faces (or fewer), two triangles each; uv_scale > 0 tiles textures at that many world units
// per repeat, else each face spans the texture once. Tiles start uv_shift before the origin of
// min and max (a box given relative to an anchor tiles as it would where the file put it).
TriangleMesh make_box(const glm::vec3& min, const glm::vec3& max, BoxFaces faces, Facing facing, float uv_scale,
                      const glm::vec3& uv_shift = glm::vec3(0));
// An axis-aligned rectangle in the plane where min and max agree; normal along +/- that axis.
TriangleMesh make_quad(const glm::vec3& min, const glm::vec3& max, int normal_axis, bool positive, float uv_scale,
                       const glm::vec3& uv_shift = glm::vec3(0));
// Reads v, vt and f (polygons are fanned into triangles); records each triangle's line.
Expected<TriangleMesh> read_obj(const std::filesystem::path& path);

// p -> transform(p) - anchor, in double precision, so that a far translation loses nothing.
void transform_mesh(TriangleMesh& mesh, const Similarity& transform, const glm::dvec3& anchor);

// Zero-area triangles and non-finite coordinates; where names the mesh (a path or a JSON pointer).
Expected<void> check_mesh_geometry(const TriangleMesh& mesh, const std::string& where);
// Closed: after welding equal positions, every edge is shared by exactly two triangles that
// traverse it in opposite directions.
Expected<void> check_mesh_closed(const TriangleMesh& mesh, const std::string& where);
// A closed mesh that bounds a convex solid, with its triangles wound outward (+1: every other
// corner lies on the back side of each triangle, (b - a) x (c - a) pointing away) or inward
// (-1); 0 for any other mesh. Seen from outside such a solid, no ray meets a triangle facing away
// before one facing it.
int convex_winding(const TriangleMesh& mesh);
// Whether a point lies inside a closed mesh (parity of crossings).
bool point_inside_closed(const glm::vec3& point, const TriangleMesh& mesh);
// Whether the interiors of two closed meshes overlap (surfaces cross, or one lies inside the other).
bool closed_meshes_overlap(const TriangleMesh& a, const TriangleMesh& b);

struct Bounds {
    glm::vec3 min{std::numeric_limits<float>::max()}, max{-std::numeric_limits<float>::max()};
    void extend(const glm::vec3& p) { min = glm::min(min, p); max = glm::max(max, p); }
};
Bounds mesh_bounds(const TriangleMesh& mesh);

}  // namespace bolyai
