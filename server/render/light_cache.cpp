#include "render/light_cache.h"

#include <algorithm>
#include <cmath>

#include "render/shading.h"
#include "space/ray_offset.h"
#include "space/ray_packet.h"
#include "util/thread_pool.h"

namespace bolyai {
namespace {

constexpr unsigned kPacketLanes = 16;

// The point of a triangle at barycentric (u, v), as Embree reports hits.
glm::vec3 point_at(const TriangleMesh& mesh, const glm::uvec3& triangle, float u, float v) {
    return (1 - u - v) * mesh.positions[triangle.x] + u * mesh.positions[triangle.y] + v * mesh.positions[triangle.z];
}

// Where a grid corner's lights are looked for: on the triangle, a hair inside it. The grid's far
// half lies off the triangle, often off its face (outside a room's wall, say), and says nothing
// of it; and from a corner on an edge where two faces meet the shadow ray starts on the other
// face and may meet it there. A ten-thousandth of the way to the centre is a small part of a
// cell (there are at most a few thousand to a side), and clear of a float's rounding.
glm::vec2 corner_sample(float u, float v) {
    if (const float sum = u + v; sum > 1) u /= sum, v /= sum;
    constexpr float kInside = 1e-4f, kCentre = 1.0f / 3;
    return {kCentre + (1 - kInside) * (u - kCentre), kCentre + (1 - kInside) * (v - kCentre)};
}

}  // namespace

LightVisibilityCache::LightVisibilityCache(const Scene& scene, const RayScene& rays) {
    if (scene.lights.size() > kMaxLights) return;
    const std::vector<Corners> jobs = lay_out_grids(rays);
    ThreadPool::shared().parallel_for(jobs.size(), [&](std::size_t job, unsigned) { see_lights(scene, rays, jobs[job]); });
    for (auto& geometry : grids_)
        for (Grid& grid : geometry)
            for (int side = 0; side < 2; ++side) {
                const std::uint8_t* corner = &corners_[side][grid.first];
                grid.same[side][0] = grid.same[side][1] = corner[0];
                grid.uniform[side] = grid.triangle_cells_agree(corner);
            }
}

std::vector<LightVisibilityCache::Corners> LightVisibilityCache::lay_out_grids(const RayScene& rays) {
    // The grid spans each triangle's edge vectors from its first vertex: a parallelogram, of which
    // the triangle is half. Its cells are square-ish, of one size for the whole scene, chosen so
    // that the corners fit the budget.
    double area = 0;
    for (unsigned g = 0; g < rays.geometry_count(); ++g) {
        const Surface& surface = rays.surface(g);
        if (surface.kind != SurfaceKind::Object) continue;
        for (const auto& t : surface.mesh->triangles) {
            const auto& p = surface.mesh->positions;
            area += double(glm::length(p[t.y] - p[t.x])) * double(glm::length(p[t.z] - p[t.x]));
        }
    }
    if (area <= 0) return {};
    cell_size_ = float(std::sqrt(area / double(kCornerBudget)));

    grids_.resize(rays.geometry_count());
    std::vector<Corners> jobs;
    std::size_t corners = 0;
    for (unsigned g = 0; g < rays.geometry_count(); ++g) {
        const Surface& surface = rays.surface(g);
        if (surface.kind != SurfaceKind::Object) continue;
        const auto& p = surface.mesh->positions;
        for (unsigned t = 0; t < surface.mesh->triangles.size(); ++t) {
            const auto& tri = surface.mesh->triangles[t];
            auto cells = [&](const glm::vec3& edge) {
                return unsigned(std::clamp(std::ceil(glm::length(edge) / cell_size_), 1.0f, 65535.0f));
            };
            Grid grid{corners, cells(p[tri.y] - p[tri.x]), cells(p[tri.z] - p[tri.x])};
            corners += std::size_t(grid.cells_u + 1) * (grid.cells_v + 1);
            grids_[g].push_back(grid);
            jobs.push_back({g, t});
        }
    }
    for (auto& side : corners_) side.assign(corners, 0);
    return jobs;
}

void LightVisibilityCache::see_lights(const Scene& scene, const RayScene& rays, const Corners& job) {
    const Surface& surface = rays.surface(job.geometry);
    const auto& triangle = surface.mesh->triangles[job.primitive];
    const Grid& grid = grids_[job.geometry][job.primitive];
    const glm::vec3 front = surface.normals[job.primitive];
    const unsigned columns = grid.cells_u + 1, count = columns * (grid.cells_v + 1);
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay16 shadows{};  // zeroed: Embree's AVX2 kernels check lanes the valid mask leaves out too
    // Sixteen corners at a time, one packet of shadow rays per light and side.
    for (unsigned first = 0; first < count; first += kPacketLanes) {
        glm::vec3 positions[kPacketLanes];
        const unsigned lanes = std::min(kPacketLanes, count - first);
        for (unsigned k = 0; k < lanes; ++k) {
            unsigned corner = first + k;
            const glm::vec2 at = corner_sample(float(corner % columns) / float(grid.cells_u),
                                               float(corner / columns) / float(grid.cells_v));
            positions[k] = point_at(*surface.mesh, triangle, at.x, at.y);
        }
        for (unsigned side = 0; side < 2; ++side) {
            const glm::vec3 normal = side == 0 ? front : -front;
            for (std::size_t l = 0; l < scene.lights.size(); ++l) {
                alignas(64) int valid[kPacketLanes] = {};
                bool any = false;
                empty_packet_rays(shadows);
                for (unsigned k = 0; k < lanes; ++k) {
                    const LightArrival arrival = light_arrival(scene.lights[l], positions[k]);
                    if (light_cosine(arrival, normal.x, normal.y, normal.z) <= 0) continue;
                    valid[k] = -1;
                    any = true;
                    set_packet_ray(shadows, int(k), offset_ray_origin(positions[k], normal), {arrival.tx, arrival.ty, arrival.tz},
                                   arrival.distance, kSolidMask);
                }
                if (!any) continue;
                occluded_packet(valid, rays.handle(), context, shadows);
                for (unsigned k = 0; k < lanes; ++k)
                    if (valid[k] && shadows.tfar[k] >= 0)  // -inf when occluded
                        corners_[side][grid.first + first + k] |= std::uint8_t(1u << l);
            }
        }
    }
}

bool LightVisibilityCache::Grid::triangle_cells_agree(const std::uint8_t* corner) const {
    // The cells a point of the triangle (u + v <= 1) can fall in: those whose first corner has
    // u + v <= 1, and a hair beyond for barycentrics rounded outwards (a few units in the last
    // place of 1). The grid's other half lies off the triangle, often off its face.
    constexpr double kRoundedOutwards = 1e-5;
    const unsigned columns = cells_u + 1;
    for (unsigned j = 0; j < cells_v; ++j)
        for (unsigned i = 0; i < cells_u && double(i) / cells_u + double(j) / cells_v <= 1 + kRoundedOutwards; ++i) {
            const std::uint8_t* cell = corner + j * columns + i;
            if (cell[0] != corner[0] || cell[1] != corner[0] || cell[columns] != corner[0] || cell[columns + 1] != corner[0])
                return false;
        }
    return true;
}

void LightVisibilityCache::locate_on_triangle(unsigned geometry, unsigned primitive, const float* u, const float* v,
                                              const int* back, Cell* cells) const {
    if (geometry >= grids_.size() || grids_[geometry].empty()) {
        std::fill_n(cells, kPacketLanes, Cell{});
        return;
    }
    const Grid& grid = grids_[geometry][primitive];
    alignas(64) std::uint32_t offset[kPacketLanes];
    #pragma omp simd
    for (unsigned k = 0; k < kPacketLanes; ++k) offset[k] = grid.cell_at(u[k], v[k]);
    const unsigned columns = grid.cells_u + 1;
    for (unsigned k = 0; k < kPacketLanes; ++k) {
        const std::uint8_t* row = &corners_[back[k] ? 1 : 0][grid.first + offset[k]];
        __builtin_prefetch(row);
        __builtin_prefetch(row + columns);
        cells[k] = {row, columns};
    }
}

}  // namespace bolyai
