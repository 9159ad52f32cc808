// Mesh sources of the scene format (boxes, quads; OBJ files in scene/obj.h, glTF in
// scene/gltf.h), what every source shares (shading normals, degenerate triangles, merging) and the
// checks a mesh must pass.
#pragma once

#include <array>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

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

// p -> transform(p) - anchor, in double precision, so that a far translation loses nothing;
// normals turn with the rotation.
void transform_mesh(TriangleMesh& mesh, const Similarity& transform, const glm::dvec3& anchor);

// Zero area, relative to the longest edge: a sliver whose area is at float rounding level has no
// usable normal, whatever the scene's scale.
bool is_degenerate_triangle(const TriangleMesh& mesh, std::size_t triangle);
// Per corner (three per triangle) of mesh's triangles, the unit shading normal that smooths across
// the edges where faces meet at less than crease_deg: the angle-weighted mean of the normals of
// the faces around the corner's position (positions equal in value count as one) that lie within
// crease_deg of the corner's own face. crease_deg <= 0 gives every corner its face's normal.
// Degenerate triangles must be gone.
std::vector<glm::vec3> crease_normals(const TriangleMesh& mesh, double crease_deg);
// Clears mesh.normals if every corner's normal is its face's (within 1e-4 radians), as for a mesh
// shaded flat: the renderer then uses the geometric normal, exactly and at no cost.
void drop_flat_normals(TriangleMesh& mesh);
// One mesh of all the triangles, for surfaces that are not shaded (portals, regions): no normals;
// texture coordinates where any mesh has them (zero for the others).
TriangleMesh merge_meshes(const std::vector<const TriangleMesh*>& meshes);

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
