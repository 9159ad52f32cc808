#include "space/ray_scene.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "space/coincident.h"

namespace bolyai {
namespace {

void report_embree_error(void*, RTCError code, const char* message) {
    std::fprintf(stderr, "embree error %d: %s\n", int(code), message ? message : "");
}

}  // namespace

RTCDevice embree_device() {
    static RTCDevice device = [] {
        // BOLYAI_EMBREE_CONFIG, e.g. "max_isa=avx2", picks Embree's kernels on a machine with more.
        RTCDevice d = rtcNewDevice(std::getenv("BOLYAI_EMBREE_CONFIG"));
        if (!d) {
            std::fprintf(stderr, "cannot create the Embree device (error %d)\n", int(rtcGetDeviceError(nullptr)));
            std::abort();
        }
        rtcSetDeviceErrorFunction(d, report_embree_error, nullptr);
        return d;
    }();
    return device;
}

RayScene::RayScene(const Scene& scene) : scene_(rtcNewScene(embree_device())) {
    // Medium BVH quality traced faster than high in measurements of the thesis scenes; static
    // scenes are committed once.
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_MEDIUM);
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
        add(scene.objects[i].mesh, SurfaceKind::Object, int(i), kSolidMask);
    for (std::size_t i = 0; i < scene.portals.size(); ++i)
        portal_geometry_.push_back(add(scene.portals[i].mesh, SurfaceKind::Portal, int(i), kPortalMask));
    // Only the regions that act on light (warped and rotating ones): bodies meet the others in
    // BodySpace's own list of elements, and here their boundaries, which enclose the solids
    // inside them, would only be rays' work to pass through.
    for (std::size_t i = 0; i < scene.regions.size(); ++i) {
        const Region& region = scene.regions[i];
        if (region.warps_light()) add(region.mesh, SurfaceKind::Region, int(i), kWarpedRegionMask);
        if (region.turns_light()) add(region.mesh, SurfaceKind::Region, int(i), kRotatingRegionMask);
        turns_light_ = turns_light_ || region.turns_light();
    }
    rtcCommitScene(scene_);
    find_stacked();
    if (turns_light_) {
        std::vector<const TriangleMesh*> meshes;
        for (const Surface& surface : surfaces_) meshes.push_back(surface.mesh);
        free_space_ = FreeSpace(meshes, rotating_region_bounds(scene));
    }
}

void RayScene::find_stacked() {
    std::vector<Triangle> triangles;
    std::vector<SurfaceTriangle> of;
    for (unsigned g = 0; g < surfaces_.size(); ++g) {
        const Surface& surface = surfaces_[g];
        if (surface.kind == SurfaceKind::Object) continue;
        for (std::size_t t = 0; t < surface.mesh->triangles.size(); ++t) {
            const glm::uvec3& tri = surface.mesh->triangles[t];
            const auto& p = surface.mesh->positions;
            triangles.push_back({glm::dvec3(p[tri.x]), glm::dvec3(p[tri.y]), glm::dvec3(p[tri.z])});
            of.push_back({g, unsigned(t)});
        }
    }
    const std::vector<std::vector<int>> neighbours = coplanar_neighbours(triangles);
    std::size_t next = 0;
    for (unsigned g = 0; g < surfaces_.size(); ++g) {
        Surface& surface = surfaces_[g];
        surface.first_stacked.assign((surface.mesh ? surface.mesh->triangles.size() : 0) + 1, std::uint32_t(stacked_.size()));
        if (surface.kind == SurfaceKind::Object) continue;
        for (std::size_t t = 0; t < surface.mesh->triangles.size(); ++t, ++next) {
            surface.first_stacked[t] = std::uint32_t(stacked_.size());
            // A mesh's own triangles in one plane are one surface, crossed once.
            for (int other : neighbours[next])
                if (of[other].geometry != g) stacked_.push_back(of[other]);
            surface.stacked = surface.stacked || stacked_.size() > surface.first_stacked[t];
        }
        surface.first_stacked.back() = std::uint32_t(stacked_.size());
    }
}

std::span<const SurfaceTriangle> RayScene::stacked_on(unsigned geometry, unsigned primitive) const {
    const std::vector<std::uint32_t>& first = surfaces_[geometry].first_stacked;
    return {stacked_.data() + first[primitive], stacked_.data() + first[primitive + 1]};
}

RayScene::~RayScene() { rtcReleaseScene(scene_); }

unsigned RayScene::add(const TriangleMesh& mesh, SurfaceKind kind, int index, unsigned mask) {
    RTCGeometry geometry = rtcNewGeometry(embree_device(), RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                                 3 * sizeof(float), mesh.positions.size()));
    std::memcpy(vertices, mesh.positions.data(), mesh.positions.size() * sizeof(glm::vec3));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(unsigned), mesh.triangles.size()));
    std::memcpy(indices, mesh.triangles.data(), mesh.triangles.size() * sizeof(glm::uvec3));
    rtcSetGeometryMask(geometry, mask);
    rtcCommitGeometry(geometry);
    unsigned id = rtcAttachGeometry(scene_, geometry);
    rtcReleaseGeometry(geometry);

    Surface surface{kind, index, &mesh, {}, {}, false};
    surface.normals.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles)
        surface.normals.push_back(glm::normalize(
            glm::cross(mesh.positions[t.y] - mesh.positions[t.x], mesh.positions[t.z] - mesh.positions[t.x])));
    if (surfaces_.size() <= id) surfaces_.resize(id + 1);
    surfaces_[id] = std::move(surface);
    return id;
}

}  // namespace bolyai
