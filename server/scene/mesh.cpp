#include "scene/mesh.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <fstream>
#include <map>
#include <tuple>

namespace bolyai {
namespace {

// Texture coordinates for a face of an axis-aligned shape: vertical faces run u along their
// horizontal axis and v down the height so textures stand upright; floors and ceilings map x, z.
glm::vec2 face_uv(const glm::vec3& p, int normal_axis, const glm::vec3& min, const glm::vec3& max, float uv_scale,
                  const glm::vec3& uv_shift) {
    int u_axis = normal_axis == 0 ? 2 : 0;
    int v_axis = normal_axis == 1 ? 2 : 1;
    if (uv_scale > 0) {
        glm::vec3 q = p + uv_shift;
        float v = normal_axis == 1 ? q[v_axis] : -q[v_axis];
        return {q[u_axis] / uv_scale, v / uv_scale};
    }
    auto fraction = [&](int axis) { return max[axis] > min[axis] ? (p[axis] - min[axis]) / (max[axis] - min[axis]) : 0.0f; };
    float v = normal_axis == 1 ? fraction(v_axis) : 1 - fraction(v_axis);
    return {fraction(u_axis), v};
}

void append_face(TriangleMesh& mesh, const glm::vec3& min, const glm::vec3& max, int axis, bool positive,
                 bool reverse_winding, float uv_scale, const glm::vec3& uv_shift) {
    // (axis, a1, a2) is a right-handed cycle, so e_a1 x e_a2 = e_axis: spanning the face by
    // (a1, a2) winds it counter-clockwise about +axis, by (a2, a1) about -axis.
    int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    if (!positive) std::swap(a1, a2);
    // Corners take their coordinates from min and max as they are (min + (max - min) need not be
    // max in float), so faces of one box meet exactly and the box stays closed at any scale.
    auto corner_at = [&](bool far_a1, bool far_a2) {
        glm::vec3 corner = min;
        corner[axis] = positive ? max[axis] : min[axis];
        corner[a1] = far_a1 ? max[a1] : min[a1];
        corner[a2] = far_a2 ? max[a2] : min[a2];
        return corner;
    };
    auto first = std::uint32_t(mesh.positions.size());
    for (glm::vec3 corner : {corner_at(false, false), corner_at(true, false), corner_at(true, true), corner_at(false, true)}) {
        mesh.positions.push_back(corner);
        mesh.uvs.push_back(face_uv(corner, axis, min, max, uv_scale, uv_shift));
    }
    glm::uvec3 t0{first, first + 1, first + 2}, t1{first, first + 2, first + 3};
    if (reverse_winding) {
        std::swap(t0.y, t0.z);
        std::swap(t1.y, t1.z);
    }
    mesh.triangles.push_back(t0);
    mesh.triangles.push_back(t1);
    mesh.source_lines.insert(mesh.source_lines.end(), 2, 0);
}

}  // namespace

TriangleMesh make_box(const glm::vec3& min, const glm::vec3& max, BoxFaces faces, Facing facing, float uv_scale,
                      const glm::vec3& uv_shift) {
    TriangleMesh mesh;
    for (int face = 0; face < 6; ++face)
        if (faces.present[face])
            append_face(mesh, min, max, face / 2, face % 2 == 1, facing == Facing::Inward, uv_scale, uv_shift);
    return mesh;
}

TriangleMesh make_quad(const glm::vec3& min, const glm::vec3& max, int normal_axis, bool positive, float uv_scale,
                       const glm::vec3& uv_shift) {
    TriangleMesh mesh;
    append_face(mesh, min, max, normal_axis, positive, false, uv_scale, uv_shift);
    return mesh;
}

void transform_mesh(TriangleMesh& mesh, const Similarity& transform, const glm::dvec3& anchor) {
    for (auto& p : mesh.positions) p = glm::vec3(transform.apply_point(glm::dvec3(p)) - anchor);
    for (auto& n : mesh.normals) n = glm::vec3(glm::normalize(transform.rotation * glm::dvec3(n)));
}

bool is_degenerate_triangle(const TriangleMesh& mesh, std::size_t t) {
    const auto& tri = mesh.triangles[t];
    const glm::vec3 e1 = mesh.positions[tri.y] - mesh.positions[tri.x];
    const glm::vec3 e2 = mesh.positions[tri.z] - mesh.positions[tri.x];
    const float longest = std::max({glm::length(e1), glm::length(e2), glm::length(e2 - e1)});
    return !(glm::length(glm::cross(e1, e2)) > 1e-6f * longest * longest);
}

namespace {

// Positions equal in value, numbered in order of first appearance: an open-addressing table of
// their coordinates' bit patterns (-0 as +0), twice as large as the positions, probed linearly.
// A std::unordered_map did the same at 0.2 s for a million triangles; this is a tenth of it.
class PositionWelder {
public:
    explicit PositionWelder(std::size_t count) {
        std::size_t capacity = 16;
        while (capacity < 2 * count) capacity *= 2;
        mask_ = capacity - 1;
        slots_.assign(capacity, Slot{});
    }
    std::uint32_t id(const glm::vec3& p) {
        const glm::vec3 q = p + glm::vec3(0.0f);  // -0 + 0 is +0
        const std::uint32_t x = std::bit_cast<std::uint32_t>(q.x), y = std::bit_cast<std::uint32_t>(q.y),
                            z = std::bit_cast<std::uint32_t>(q.z);
        std::uint64_t h = (std::uint64_t(x) * 0x9E3779B97F4A7C15ull) ^ (std::uint64_t(y) * 0xBF58476D1CE4E5B9ull) ^
                          (std::uint64_t(z) * 0x94D049BB133111EBull);
        for (std::size_t i = std::size_t(h ^ (h >> 29)) & mask_;; i = (i + 1) & mask_) {
            Slot& slot = slots_[i];
            if (slot.id == kEmpty) {
                slot = {x, y, z, count_};
                return count_++;
            }
            if (slot.x == x && slot.y == y && slot.z == z) return slot.id;
        }
    }
    std::uint32_t count() const { return count_; }

private:
    static constexpr std::uint32_t kEmpty = ~0u;
    struct Slot {
        std::uint32_t x = 0, y = 0, z = 0, id = kEmpty;
    };
    std::vector<Slot> slots_;
    std::size_t mask_;
    std::uint32_t count_ = 0;
};

}  // namespace

std::vector<glm::vec3> crease_normals(const TriangleMesh& mesh, double crease_deg) {
    const std::size_t count = mesh.triangles.size();
    std::vector<glm::vec3> face(count), corners(3 * count);
    std::vector<float> angle(3 * count);  // at each corner: the weight of its face there
    for (std::size_t t = 0; t < count; ++t) {
        const glm::uvec3 tri = mesh.triangles[t];
        const glm::vec3 p[3] = {mesh.positions[tri.x], mesh.positions[tri.y], mesh.positions[tri.z]};
        face[t] = glm::normalize(glm::cross(p[1] - p[0], p[2] - p[0]));
        for (int i = 0; i < 3; ++i) {
            const glm::vec3 a = p[(i + 1) % 3] - p[i], b = p[(i + 2) % 3] - p[i];
            angle[3 * t + i] = std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
            corners[3 * t + i] = face[t];
        }
    }
    if (crease_deg <= 0) return corners;
    // Corners by welded position, in compressed rows: point -> its corners.
    PositionWelder welder(mesh.positions.size());
    std::vector<std::uint32_t> id_of(mesh.positions.size(), ~0u), point(3 * count);
    for (std::size_t c = 0; c < 3 * count; ++c) {
        std::uint32_t& id = id_of[mesh.triangles[c / 3][c % 3]];
        if (id == ~0u) id = welder.id(mesh.positions[mesh.triangles[c / 3][c % 3]]);
        point[c] = id;
    }
    const std::size_t points = welder.count();
    std::vector<std::uint32_t> first(points + 1, 0), around(3 * count);
    for (std::uint32_t p : point) ++first[p + 1];
    for (std::size_t p = 0; p < points; ++p) first[p + 1] += first[p];
    std::vector<std::uint32_t> filled(first.begin(), first.end() - 1);
    for (std::size_t c = 0; c < 3 * count; ++c) around[filled[point[c]]++] = std::uint32_t(c);
    const float cos_crease = float(std::cos(glm::radians(std::min(crease_deg, 180.0))));
    for (std::size_t p = 0; p < points; ++p)
        for (std::uint32_t a = first[p]; a < first[p + 1]; ++a) {
            const std::uint32_t corner = around[a];
            const glm::vec3 own = face[corner / 3];
            glm::vec3 sum(0);
            for (std::uint32_t b = first[p]; b < first[p + 1]; ++b) {
                const std::uint32_t other = around[b];
                const glm::vec3 n = face[other / 3];
                if (glm::dot(own, n) >= cos_crease) sum += angle[other] * n;
            }
            const float length = glm::length(sum);
            corners[corner] = length > 0 ? sum / length : own;
        }
    return corners;
}

void drop_flat_normals(TriangleMesh& mesh) {
    if (mesh.normals.empty()) return;
    // 1e-4 radians: a hundredth of a degree, far below what shading shows and far above float
    // rounding of a normal summed from coplanar faces.
    constexpr float kFlat = 1e-4f;
    for (const glm::uvec3& tri : mesh.triangles) {
        const glm::vec3 face = glm::normalize(
            glm::cross(mesh.positions[tri.y] - mesh.positions[tri.x], mesh.positions[tri.z] - mesh.positions[tri.x]));
        for (unsigned vertex : {tri.x, tri.y, tri.z}) {
            const glm::vec3 n = mesh.normals[vertex];
            if (!(glm::dot(n, face) > 0 && glm::length(glm::cross(n, face)) < kFlat)) return;
        }
    }
    mesh.normals.clear();
}

TriangleMesh merge_meshes(const std::vector<const TriangleMesh*>& meshes) {
    TriangleMesh merged;
    const bool textured = std::any_of(meshes.begin(), meshes.end(), [](const TriangleMesh* m) { return !m->uvs.empty(); });
    for (const TriangleMesh* mesh : meshes) {
        const auto first = std::uint32_t(merged.positions.size());
        merged.positions.insert(merged.positions.end(), mesh->positions.begin(), mesh->positions.end());
        if (textured) {
            if (mesh->uvs.empty())
                merged.uvs.resize(merged.positions.size(), glm::vec2(0));
            else
                merged.uvs.insert(merged.uvs.end(), mesh->uvs.begin(), mesh->uvs.end());
        }
        for (const glm::uvec3& tri : mesh->triangles) merged.triangles.push_back(tri + first);
        merged.source_lines.insert(merged.source_lines.end(), mesh->source_lines.begin(), mesh->source_lines.end());
        merged.source_lines.resize(merged.triangles.size(), 0);
    }
    return merged;
}

Expected<void> check_mesh_geometry(const TriangleMesh& mesh, const std::string& where) {
    for (std::size_t v = 0; v < mesh.positions.size(); ++v)
        if (glm::any(glm::isnan(mesh.positions[v])) || glm::any(glm::isinf(mesh.positions[v])))
            return Error{where + ": vertex " + std::to_string(v + 1) + " has a non-finite coordinate"};
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tri = mesh.triangles[t];
        auto at = [&] {
            int line = t < mesh.source_lines.size() ? mesh.source_lines[t] : 0;
            return line > 0 ? where + ":" + std::to_string(line) : where + ": triangle " + std::to_string(t + 1);
        };
        // Texture lookups turn a coordinate into an index: a non-finite one would point anywhere.
        if (!mesh.uvs.empty())
            for (unsigned corner : {tri.x, tri.y, tri.z})
                if (!std::isfinite(mesh.uvs[corner].x) || !std::isfinite(mesh.uvs[corner].y))
                    return Error{at() + ": a texture coordinate is not finite; expected finite numbers"};
        if (is_degenerate_triangle(mesh, t))
            return Error{at() + ": degenerate triangle (zero area); expected three distinct, non-collinear corners"};
    }
    return {};
}

Expected<void> check_mesh_closed(const TriangleMesh& mesh, const std::string& where) {
    std::map<std::tuple<float, float, float>, std::uint32_t> welded;
    std::vector<std::uint32_t> weld(mesh.positions.size());
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
        const auto& p = mesh.positions[v];
        weld[v] = welded.try_emplace({p.x, p.y, p.z}, std::uint32_t(welded.size())).first->second;
    }
    // Directed edge -> count; a closed, consistently wound surface has each directed edge once
    // and its reverse once.
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (const auto& tri : mesh.triangles) {
        std::uint32_t c[3] = {weld[tri.x], weld[tri.y], weld[tri.z]};
        for (int e = 0; e < 3; ++e) ++directed[{c[e], c[(e + 1) % 3]}];
    }
    for (const auto& [edge, count] : directed) {
        auto reverse = directed.find({edge.second, edge.first});
        int reverse_count = reverse == directed.end() ? 0 : reverse->second;
        if (count != 1 || reverse_count != 1) {
            const auto& p = mesh.positions[std::find(weld.begin(), weld.end(), edge.first) - weld.begin()];
            return Error{where + ": the region's mesh is not closed (an edge at (" + std::to_string(p.x) + ", " +
                         std::to_string(p.y) + ", " + std::to_string(p.z) +
                         ") is not shared by exactly two consistently wound triangles); expected a closed surface"};
        }
    }
    return {};
}

int convex_winding(const TriangleMesh& mesh) {
    if (mesh.triangles.empty() || !check_mesh_closed(mesh, "")) return 0;
    // In double, exactly for meshes with few distinct coordinates (a box's corners share theirs,
    // so its own corners give exact zeros): a mesh convex only up to rounding is left out.
    bool corners_behind = true, corners_in_front = true;
    for (const auto& triangle : mesh.triangles) {
        const glm::dvec3 a(mesh.positions[triangle.x]), b(mesh.positions[triangle.y]), c(mesh.positions[triangle.z]);
        const glm::dvec3 normal = glm::cross(b - a, c - a);
        for (const glm::vec3& corner : mesh.positions) {
            const double side = glm::dot(glm::dvec3(corner) - a, normal);
            corners_behind = corners_behind && side <= 0, corners_in_front = corners_in_front && side >= 0;
        }
        if (!corners_behind && !corners_in_front) return 0;
    }
    return corners_behind ? 1 : -1;
}

namespace {

bool segment_crosses_triangle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& v0, const glm::dvec3& v1,
                              const glm::dvec3& v2) {
    // Moller-Trumbore on the segment, strict inequalities: touching is not overlapping.
    glm::dvec3 d = b - a, e1 = v1 - v0, e2 = v2 - v0;
    glm::dvec3 p = glm::cross(d, e2);
    double det = glm::dot(e1, p);
    if (std::abs(det) < 1e-300) return false;
    glm::dvec3 s = a - v0;
    double u = glm::dot(s, p) / det;
    if (u <= 0 || u >= 1) return false;
    glm::dvec3 q = glm::cross(s, e1);
    double v = glm::dot(d, q) / det;
    if (v <= 0 || u + v >= 1) return false;
    double t = glm::dot(e2, q) / det;
    return t > 0 && t < 1;
}

}  // namespace

bool point_inside_closed(const glm::vec3& point, const TriangleMesh& mesh) {
    // Parity of crossings along a direction no axis-aligned scene is likely to graze.
    const glm::dvec3 direction = glm::normalize(glm::dvec3(0.5773, 0.6123, 0.5403));
    glm::dvec3 a(point), b = a + direction * 1e30;
    int crossings = 0;
    for (const auto& tri : mesh.triangles)
        crossings += segment_crosses_triangle(a, b, mesh.positions[tri.x], mesh.positions[tri.y], mesh.positions[tri.z]);
    return crossings % 2 == 1;
}

namespace {

bool surfaces_cross(const TriangleMesh& a, const TriangleMesh& b) {
    for (const auto& ta : a.triangles) {
        glm::dvec3 corners[3] = {a.positions[ta.x], a.positions[ta.y], a.positions[ta.z]};
        for (int e = 0; e < 3; ++e)
            for (const auto& tb : b.triangles)
                if (segment_crosses_triangle(corners[e], corners[(e + 1) % 3], b.positions[tb.x], b.positions[tb.y],
                                             b.positions[tb.z]))
                    return true;
    }
    return false;
}

}  // namespace

Bounds mesh_bounds(const TriangleMesh& mesh) {
    Bounds bounds;
    for (const auto& p : mesh.positions) bounds.extend(p);
    return bounds;
}

bool closed_meshes_overlap(const TriangleMesh& a, const TriangleMesh& b) {
    Bounds ba = mesh_bounds(a), bb = mesh_bounds(b);
    if (glm::any(glm::lessThanEqual(ba.max, bb.min)) || glm::any(glm::lessThanEqual(bb.max, ba.min))) return false;
    if (surfaces_cross(a, b) || surfaces_cross(b, a)) return true;
    // No crossing surfaces: overlap only if one lies wholly inside the other. A vertex may sit
    // on the other's surface (identical boxes), so also try each mesh's bounds centre.
    auto inside_both = [](const glm::vec3& p, const TriangleMesh& own, const TriangleMesh& other) {
        return point_inside_closed(p, own) && point_inside_closed(p, other);
    };
    glm::vec3 centre_a = (ba.min + ba.max) * 0.5f, centre_b = (bb.min + bb.max) * 0.5f;
    return point_inside_closed(a.positions[0], b) || point_inside_closed(b.positions[0], a) ||
           inside_both(centre_a, a, b) || inside_both(centre_b, b, a);
}

}  // namespace bolyai
