#include "space/coincident.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "scene/mesh.h"

namespace bolyai {
namespace {

Triangle triangle_of(const TriangleMesh& mesh, std::size_t t) {
    const auto& tri = mesh.triangles[t];
    return {glm::dvec3(mesh.positions[tri.x]), glm::dvec3(mesh.positions[tri.y]), glm::dvec3(mesh.positions[tri.z])};
}

glm::dvec3 unit_normal(const Triangle& t) { return glm::normalize(glm::cross(t.b - t.a, t.c - t.a)); }

}  // namespace

double coincidence_tolerance(const glm::dvec3& point) {
    // The offset's constants (offset_ray_coordinate): 256 ULPs, or 1/65536 below |p| < 1/32.
    const float largest = float(std::max({std::abs(point.x), std::abs(point.y), std::abs(point.z)}));
    const float ulp = std::nextafter(largest, std::numeric_limits<float>::infinity()) - largest;
    return std::max(256.0 * double(ulp), 1.0 / 65536.0);
}

bool passes_through(const Triangle& triangle, const glm::dvec3& point) {
    return glm::length(closest_point_on_triangle(point, triangle) - point) <= coincidence_tolerance(point);
}

std::vector<std::vector<int>> coplanar_neighbours(std::span<const Triangle> triangles) {
    const int n = int(triangles.size());
    std::vector<glm::dvec3> low(n), high(n);
    for (int i = 0; i < n; ++i) {
        const Triangle& t = triangles[i];
        glm::dvec3 lo = glm::min(t.a, glm::min(t.b, t.c)), hi = glm::max(t.a, glm::max(t.b, t.c));
        const double reach = coincidence_tolerance(glm::max(glm::abs(lo), glm::abs(hi)));
        low[i] = lo - reach, high[i] = hi + reach;
    }
    // Sweep along x: only triangles whose bounds overlap there are compared.
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return low[a].x < low[b].x; });
    std::vector<std::vector<int>> neighbours(n);
    auto lies_on = [&](int other, int on) {
        const Triangle& plane = triangles[on];
        const glm::dvec3 normal = unit_normal(plane);
        for (const glm::dvec3& corner : {triangles[other].a, triangles[other].b, triangles[other].c})
            if (std::abs(glm::dot(corner - plane.a, normal)) > coincidence_tolerance(corner)) return false;
        return true;
    };
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n && low[order[j]].x <= high[order[i]].x; ++j) {
            const int a = order[i], b = order[j];
            if (glm::any(glm::greaterThan(low[a], high[b])) || glm::any(glm::greaterThan(low[b], high[a]))) continue;
            if (lies_on(b, a)) neighbours[a].push_back(b);
            if (lies_on(a, b)) neighbours[b].push_back(a);
        }
    for (auto& list : neighbours) std::sort(list.begin(), list.end());
    return neighbours;
}

bool inside_beyond(const TriangleMesh& mesh, const glm::dvec3& point, const glm::dvec3& direction) {
    // The nearest boundary triangle the point lies on decides (at an edge of the mesh, the face
    // nearer the point).
    double nearest = std::numeric_limits<double>::infinity();
    bool inside = false;
    const double tolerance = coincidence_tolerance(point);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const Triangle triangle = triangle_of(mesh, t);
        const double distance = glm::length(closest_point_on_triangle(point, triangle) - point);
        if (distance > tolerance || distance >= nearest) continue;
        nearest = distance;
        inside = glm::dot(unit_normal(triangle), direction) < 0;
    }
    return nearest <= tolerance ? inside : point_inside_closed(glm::vec3(point), mesh);
}

namespace {

bool goes_on_inside(const Region& region, const glm::dvec3& point, const glm::dvec3& direction) {
    const Bounds bounds = mesh_bounds(region.mesh);
    const double reach = coincidence_tolerance(point);
    if (glm::any(glm::lessThan(point + reach, glm::dvec3(bounds.min))) ||
        glm::any(glm::greaterThan(point - reach, glm::dvec3(bounds.max))))
        return false;
    return inside_beyond(region.mesh, point, direction);
}

}  // namespace

int warped_region_beyond(const Scene& scene, const glm::dvec3& point, const glm::dvec3& direction) {
    for (std::size_t r = 0; r < scene.regions.size(); ++r)
        if (scene.regions[r].warps_light() && goes_on_inside(scene.regions[r], point, direction)) return int(r);
    return -1;
}

TurningRegions rotating_regions_beyond(const Scene& scene, const glm::dvec3& point, const glm::dvec3& direction) {
    TurningRegions inside;
    for (std::size_t r = 0; r < scene.regions.size(); ++r)
        if (scene.regions[r].turns_light() && goes_on_inside(scene.regions[r], point, direction)) inside.add(int(r));
    return inside;
}

}  // namespace bolyai
