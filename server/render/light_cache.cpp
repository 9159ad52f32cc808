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

// Shadow rays from sample points, sixteen to a packet: one packet per light and side, each lane
// offset along its own point's normal. A point's lights go to seen[side][its index].
class SampleTracer {
public:
    SampleTracer(const Scene& scene, const RayScene& rays, std::array<std::uint8_t*, 2> seen)
        : scene_(scene), rays_(rays), seen_(seen) {
        rtcInitIntersectContext(&context_);
    }
    void add(const glm::vec3& position, const glm::vec3& front, std::size_t index) {
        lanes_[filled_++] = {position, front, index};
        if (filled_ == kLanes) trace();
    }
    void finish() {
        if (filled_ > 0) trace();
    }

private:
    void trace() {
        for (unsigned side = 0; side < 2; ++side)
            for (std::size_t l = 0; l < scene_.lights.size(); ++l) {
                alignas(64) int valid[kLanes] = {};
                bool any = false;
                empty_packet_rays(shadows_);
                for (unsigned k = 0; k < filled_; ++k) {
                    const glm::vec3 normal = side == 0 ? lanes_[k].front : -lanes_[k].front;
                    const LightArrival arrival = light_arrival(scene_.lights[l], lanes_[k].position);
                    if (light_cosine(arrival, normal.x, normal.y, normal.z) <= 0) continue;
                    valid[k] = -1;
                    any = true;
                    set_packet_ray(shadows_, int(k), offset_ray_origin(lanes_[k].position, normal),
                                   {arrival.tx, arrival.ty, arrival.tz}, arrival.distance, kSolidMask);
                }
                if (!any) continue;
                occluded_packet(valid, rays_.handle(), context_, shadows_);
                for (unsigned k = 0; k < filled_; ++k)
                    if (valid[k] && shadows_.tfar[k] >= 0)  // -inf when occluded
                        seen_[side][lanes_[k].index] |= std::uint8_t(1u << l);
            }
        filled_ = 0;
    }

    struct Lane {
        glm::vec3 position, front;
        std::size_t index;
    };
    const Scene& scene_;
    const RayScene& rays_;
    std::array<std::uint8_t*, 2> seen_;
    RTCIntersectContext context_;
    RTCRay16 shadows_{};  // zeroed: Embree's AVX2 kernels check lanes the valid mask leaves out too
    Lane lanes_[kLanes];
    unsigned filled_ = 0;
};

}  // namespace

LightVisibilityCache::LightVisibilityCache(const Scene& scene, const RayScene& rays) {
    if (scene.lights.size() > kMaxLights) return;
    const Layout layout = lay_out_grids(rays);
    std::array<std::vector<std::uint8_t>, 2> vertex_seen;
    for (auto& side : vertex_seen) side.assign(layout.vertex_samples.size(), 0);
    const std::size_t vertex_runs = (layout.vertex_samples.size() + kCornersPerRun - 1) / kCornersPerRun;
    sample_count_ = layout.grid_corners + layout.vertex_samples.size();
    ThreadPool::shared().parallel_for(layout.runs.size() + vertex_runs, [&](std::size_t job, unsigned) {
        if (job < layout.runs.size()) return see_lights(scene, rays, layout, layout.runs[job]);
        SampleTracer tracer(scene, rays, {vertex_seen[0].data(), vertex_seen[1].data()});
        const std::size_t first = (job - layout.runs.size()) * kCornersPerRun;
        for (std::size_t s = first; s < std::min(first + kCornersPerRun, layout.vertex_samples.size()); ++s)
            tracer.add(layout.vertex_samples[s].position, layout.vertex_samples[s].normal, s);
        tracer.finish();
    });
    for (unsigned g = 0; g < grids_.size(); ++g) {
        if (layout.shared[g].empty()) continue;
        const std::vector<std::int32_t>& sample = layout.vertex_sample[g];
        const std::vector<glm::uvec3>& triangles = rays.surface(g).mesh->triangles;
        for (unsigned t = 0; t < triangles.size(); ++t) {
            if (!layout.shared[g][t]) continue;
            // The one cell's corners at barycentrics (0, 0), (1, 0), (0, 1), (1, 1): the vertices
            // in order, then the second again (the fourth lies off the triangle).
            const glm::uvec3& tri = triangles[t];
            const std::size_t first = grids_[g][t].first;
            for (int side = 0; side < 2; ++side) {
                corners_[side][first] = vertex_seen[side][sample[tri.x]];
                corners_[side][first + 1] = corners_[side][first + 3] = vertex_seen[side][sample[tri.y]];
                corners_[side][first + 2] = vertex_seen[side][sample[tri.z]];
            }
        }
    }
    for (auto& geometry : grids_)
        for (Grid& grid : geometry)
            for (int side = 0; side < 2; ++side) {
                const std::uint8_t* corner = &corners_[side][grid.first];
                grid.same[side][0] = grid.same[side][1] = corner[0];
                grid.uniform[side] = grid.triangle_cells_agree(corner);
            }
}

LightVisibilityCache::Layout LightVisibilityCache::lay_out_grids(const RayScene& rays) {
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

    Layout layout;
    grids_.resize(rays.geometry_count());
    layout.shared.resize(rays.geometry_count());
    layout.vertex_sample.resize(rays.geometry_count());
    std::size_t corners = 0;
    for (unsigned g = 0; g < rays.geometry_count(); ++g) {
        const Surface& surface = rays.surface(g);
        if (surface.kind != SurfaceKind::Object) continue;
        const TriangleMesh& mesh = *surface.mesh;
        const auto& p = mesh.positions;
        auto cells = [&](const glm::vec3& edge) {
            return unsigned(std::clamp(std::ceil(glm::length(edge) / cell_size_), 1.0f, 65535.0f));
        };
        grids_[g].reserve(mesh.triangles.size());
        for (const auto& tri : mesh.triangles) grids_[g].push_back({0, cells(p[tri.y] - p[tri.x]), cells(p[tri.z] - p[tri.x])});
        share_vertex_samples(surface, layout, g);
        std::size_t run_corners = 0;
        for (unsigned t = 0; t < mesh.triangles.size(); ++t) {
            Grid& grid = grids_[g][t];
            grid.first = corners;
            const std::size_t count = std::size_t(grid.cells_u + 1) * (grid.cells_v + 1);
            corners += count;
            if (!layout.shared[g].empty() && layout.shared[g][t]) continue;
            if (layout.runs.empty() || layout.runs.back().geometry != g || run_corners >= kCornersPerRun) {
                layout.runs.push_back({g, t, t + 1});
                run_corners = 0;
            } else {
                layout.runs.back().end_primitive = t + 1;
            }
            run_corners += count;
            layout.grid_corners += count;
        }
    }
    for (auto& side : corners_) side.assign(corners, 0);
    return layout;
}

void LightVisibilityCache::share_vertex_samples(const Surface& surface, Layout& layout, unsigned geometry) {
    // A triangle whose edges are at most three cells long would have up to sixteen corners of
    // its own; its vertices are shared with its neighbours' (about six to a vertex in a mesh), so
    // a mesh of small triangles has half a sample per triangle, at most three cells apart. Only
    // where the mesh is smooth there: a vertex's sample looks along the mean of its triangles'
    // normals, and a corner of a box, say, would look along none of its faces'.
    constexpr float kSharedCells = 3;
    const float kSmooth = std::cos(glm::radians(20.0f));
    std::vector<Grid>& grids = grids_[geometry];
    const TriangleMesh& mesh = *surface.mesh;
    const auto& p = mesh.positions;
    const float longest_shared = kSharedCells * cell_size_;
    std::vector<std::uint8_t> shared(grids.size(), 0);
    std::vector<glm::vec3> vertex_normal;
    for (unsigned t = 0; t < grids.size(); ++t) {
        const glm::uvec3& tri = mesh.triangles[t];
        if (std::max({glm::length(p[tri.y] - p[tri.x]), glm::length(p[tri.z] - p[tri.y]), glm::length(p[tri.x] - p[tri.z])}) >
            longest_shared)
            continue;
        if (vertex_normal.empty()) vertex_normal.assign(p.size(), glm::vec3(0));
        shared[t] = 1;
        // Weighted by area: the cross product's length is twice it.
        const glm::vec3 weighted = glm::cross(p[tri.y] - p[tri.x], p[tri.z] - p[tri.x]);
        for (unsigned vertex : {tri.x, tri.y, tri.z}) vertex_normal[vertex] += weighted;
    }
    if (vertex_normal.empty()) return;
    for (glm::vec3& normal : vertex_normal)
        if (const float length = glm::length(normal); length > 0) normal /= length;
    std::vector<std::int32_t> sample(mesh.positions.size(), -1);
    for (unsigned t = 0; t < grids.size(); ++t) {
        if (!shared[t]) continue;
        const glm::uvec3& tri = mesh.triangles[t];
        const glm::vec3& face = surface.normals[t];
        shared[t] = glm::dot(face, vertex_normal[tri.x]) >= kSmooth && glm::dot(face, vertex_normal[tri.y]) >= kSmooth &&
                    glm::dot(face, vertex_normal[tri.z]) >= kSmooth;
        if (!shared[t]) continue;
        grids[t].cells_u = grids[t].cells_v = 1;
        for (unsigned vertex : {tri.x, tri.y, tri.z})
            if (sample[vertex] < 0) {
                sample[vertex] = std::int32_t(layout.vertex_samples.size());
                layout.vertex_samples.push_back({p[vertex], vertex_normal[vertex]});
            }
    }
    layout.shared[geometry] = std::move(shared);
    layout.vertex_sample[geometry] = std::move(sample);
}

void LightVisibilityCache::see_lights(const Scene& scene, const RayScene& rays, const Layout& layout, const Corners& run) {
    const Surface& surface = rays.surface(run.geometry);
    const std::vector<Grid>& grids = grids_[run.geometry];
    const std::vector<std::uint8_t>& shared = layout.shared[run.geometry];
    // The run's corners sixteen at a time, across its triangles.
    SampleTracer tracer(scene, rays, {corners_[0].data(), corners_[1].data()});
    for (unsigned t = run.first_primitive; t < run.end_primitive; ++t) {
        if (!shared.empty() && shared[t]) continue;
        const Grid& grid = grids[t];
        const auto& triangle = surface.mesh->triangles[t];
        const unsigned columns = grid.cells_u + 1, count = columns * (grid.cells_v + 1);
        for (unsigned corner = 0; corner < count; ++corner) {
            const glm::vec2 at = corner_sample(float(corner % columns) / float(grid.cells_u),
                                               float(corner / columns) / float(grid.cells_v));
            tracer.add(point_at(*surface.mesh, triangle, at.x, at.y), surface.normals[t], grid.first + corner);
        }
    }
    tracer.finish();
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
