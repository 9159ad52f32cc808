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

}  // namespace

LightVisibilityCache::LightVisibilityCache(const Scene& scene, const RayScene& rays) {
    if (scene.lights.size() > kMaxLights) return;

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
    if (area <= 0) return;
    cell_size_ = float(std::sqrt(area / double(kCornerBudget)));

    grids_.resize(rays.geometry_count());
    struct Job {
        unsigned geometry, primitive;
    };
    std::vector<Job> jobs;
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

    ThreadPool::shared().parallel_for(jobs.size(), [&](std::size_t job, unsigned) {
        const Surface& surface = rays.surface(jobs[job].geometry);
        const auto& triangle = surface.mesh->triangles[jobs[job].primitive];
        const Grid& grid = grids_[jobs[job].geometry][jobs[job].primitive];
        const glm::vec3 front = surface.normals[jobs[job].primitive];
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
                positions[k] = point_at(*surface.mesh, triangle, float(corner % columns) / float(grid.cells_u),
                                        float(corner / columns) / float(grid.cells_v));
            }
            for (unsigned side = 0; side < 2; ++side) {
                const glm::vec3 normal = side == 0 ? front : -front;
                for (std::size_t l = 0; l < scene.lights.size(); ++l) {
                    alignas(64) int valid[kPacketLanes] = {};
                    bool any = false;
                    empty_packet_rays(shadows);
                    for (unsigned k = 0; k < lanes; ++k) {
                        LightSample sample = sample_light(scene.lights[l], positions[k], normal);
                        if (sample.cosine <= 0) continue;
                        valid[k] = -1;
                        any = true;
                        set_packet_ray(shadows, int(k), offset_ray_origin(positions[k], normal), sample.to_light,
                                       sample.distance, kSolidMask);
                    }
                    if (!any) continue;
                    occluded_packet(valid, rays.handle(), context, shadows);
                    for (unsigned k = 0; k < lanes; ++k)
                        if (valid[k] && shadows.tfar[k] >= 0)  // -inf when occluded
                            corners_[side][grid.first + first + k] |= std::uint8_t(1u << l);
                }
            }
        }
    });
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
