#include "render/light_cache.h"

#include <algorithm>
#include <cmath>

#include "render/shading.h"
#include "space/ray_offset.h"
#include "space/ray_packet.h"
#include "util/lanes.h"
#include "util/thread_pool.h"

namespace bolyai {
namespace {

// Corners sampled by one task of the thread pool: enough to fill packets across small triangles
// and to amortise the task, few enough that the tasks of a small scene spread over the threads.
constexpr std::size_t kCornersPerRun = 256;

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
        std::size_t run_corners = 0;
        for (unsigned t = 0; t < surface.mesh->triangles.size(); ++t) {
            const auto& tri = surface.mesh->triangles[t];
            auto cells = [&](const glm::vec3& edge) {
                return unsigned(std::clamp(std::ceil(glm::length(edge) / cell_size_), 1.0f, 65535.0f));
            };
            Grid grid{corners, cells(p[tri.y] - p[tri.x]), cells(p[tri.z] - p[tri.x])};
            const std::size_t count = std::size_t(grid.cells_u + 1) * (grid.cells_v + 1);
            corners += count;
            grids_[g].push_back(grid);
            if (jobs.empty() || jobs.back().geometry != g || run_corners >= kCornersPerRun) {
                jobs.push_back({g, t, t + 1});
                run_corners = 0;
            } else {
                jobs.back().end_primitive = t + 1;
            }
            run_corners += count;
        }
    }
    for (auto& side : corners_) side.assign(corners, 0);
    return jobs;
}

void LightVisibilityCache::see_lights(const Scene& scene, const RayScene& rays, const Corners& run) {
    const Surface& surface = rays.surface(run.geometry);
    const std::vector<Grid>& grids = grids_[run.geometry];
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRay16 shadows{};  // zeroed: Embree's AVX2 kernels check lanes the valid mask leaves out too
    // The run's corners sixteen at a time, across its triangles: one packet of shadow rays per
    // light and side, each lane offset along its own triangle's normal.
    struct Lane {
        glm::vec3 position, front;
        std::size_t corner;  // in corners_
    };
    Lane lanes[kLanes];
    int filled = 0;
    const auto trace = [&] {
        for (unsigned side = 0; side < 2; ++side)
            for (std::size_t l = 0; l < scene.lights.size(); ++l) {
                alignas(64) int valid[kLanes] = {};
                bool any = false;
                empty_packet_rays(shadows);
                for (int k = 0; k < filled; ++k) {
                    const glm::vec3 normal = side == 0 ? lanes[k].front : -lanes[k].front;
                    const LightArrival arrival = light_arrival(scene.lights[l], lanes[k].position);
                    if (light_cosine(arrival, normal.x, normal.y, normal.z) <= 0) continue;
                    valid[k] = -1;
                    any = true;
                    set_packet_ray(shadows, k, offset_ray_origin(lanes[k].position, normal),
                                   {arrival.tx, arrival.ty, arrival.tz}, arrival.distance, kSolidMask);
                }
                if (!any) continue;
                occluded_packet(valid, rays.handle(), context, shadows);
                for (int k = 0; k < filled; ++k)
                    if (valid[k] && shadows.tfar[k] >= 0)  // -inf when occluded
                        corners_[side][lanes[k].corner] |= std::uint8_t(1u << l);
            }
        filled = 0;
    };
    for (unsigned t = run.first_primitive; t < run.end_primitive; ++t) {
        const Grid& grid = grids[t];
        const auto& triangle = surface.mesh->triangles[t];
        const unsigned columns = grid.cells_u + 1, count = columns * (grid.cells_v + 1);
        for (unsigned corner = 0; corner < count; ++corner) {
            const glm::vec2 at = corner_sample(float(corner % columns) / float(grid.cells_u),
                                               float(corner / columns) / float(grid.cells_v));
            lanes[filled++] = {point_at(*surface.mesh, triangle, at.x, at.y), surface.normals[t], grid.first + corner};
            if (filled == kLanes) trace();
        }
    }
    if (filled > 0) trace();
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
        std::fill_n(cells, kLanes, Cell{});
        return;
    }
    const Grid& grid = grids_[geometry][primitive];
    alignas(64) std::uint32_t offset[kLanes];
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k) offset[k] = grid.cell_at(u[k], v[k]);
    const unsigned columns = grid.cells_u + 1;
    for (int k = 0; k < kLanes; ++k) {
        const std::uint8_t* row = &corners_[back[k] ? 1 : 0][grid.first + offset[k]];
        __builtin_prefetch(row);
        __builtin_prefetch(row + columns);
        cells[k] = {row, columns};
    }
}

}  // namespace bolyai
