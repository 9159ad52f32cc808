#include "render/eye_views.h"

#include <bit>

#include "scene/mesh.h"
#include "space/laws.h"

namespace bolyai {
namespace {

// Views beyond views beyond the eye's: a tunnel's inside, and what lies past its far end.
constexpr int kMaxDepth = 2;

}  // namespace

SquareFaces::SquareFaces(const Scene& scene, const RayScene& rays) {
    factor_.assign(scene.regions.size(), 0), axis_.assign(scene.regions.size(), glm::dvec3(0));
    for (std::size_t r = 0; r < scene.regions.size(); ++r) {
        if (!scene.regions[r].affects_rays()) continue;
        const Warp<double> warp(scene.regions[r].warped);
        factor_[r] = warp.factor, axis_[r] = glm::normalize(warp.axis);
    }
    for (unsigned g = 0; g < rays.geometry_count(); ++g) {
        const Surface& surface = rays.surface(g);
        first_triangle_.push_back(int(face_of_.size()));
        face_of_.insert(face_of_.end(), surface.mesh->triangles.size(), -1);
        if (surface.kind != SurfaceKind::Region || !scene.regions[surface.index].affects_rays()) continue;
        const int region = surface.index;
        const glm::dvec3 axis = axis_[region];
        const Bounds bounds = mesh_bounds(*surface.mesh);
        const double centre = glm::dot(axis, (glm::dvec3(bounds.min) + glm::dvec3(bounds.max)) / 2.0);
        const TriangleMesh& mesh = *surface.mesh;
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            const double a = glm::dot(axis, glm::dvec3(mesh.positions[mesh.triangles[t].x])),
                         b = glm::dot(axis, glm::dvec3(mesh.positions[mesh.triangles[t].y])),
                         c = glm::dot(axis, glm::dvec3(mesh.positions[mesh.triangles[t].z]));
            // Square to the axis: its corners at one distance along it (exactly, as a box's are;
            // a face square only up to rounding would give its rays eyes a hair apart).
            if (a != b || a != c) continue;
            int face = 0;
            while (face < int(faces_.size()) && !(faces_[face].geometry == g && faces_[face].offset == a)) ++face;
            if (face == int(faces_.size())) faces_.push_back({g, region, a, centre > a ? 1.0 : -1.0});
            face_of_[first_triangle_[g] + t] = face;
        }
    }
}

void EyeViews::prepare(const PrimaryVisibility& visibility, const SquareFaces& faces, const PrimaryVisibility::Eye& eye,
                       int eye_region) {
    constexpr int kMaxViews = 8;
    if (views_.size() < kMaxViews) views_.resize(kMaxViews);
    views_[0].eye = glm::dvec3(eye.origin), views_[0].region = eye_region, views_[0].depth = 0, views_[0].next.clear();
    visibility.prepare(eye, views_[0].view);
    count_ = 1;
    if (!views_[0].view.serves()) return;
    for (int from = 0; from < count_; ++from) {
        if (views_[from].depth == kMaxDepth) continue;
        for (int face = 0; face < int(faces.faces_.size()) && count_ < kMaxViews; ++face) {
            const SquareFaces::Face& crossed = faces.faces_[face];
            const glm::dvec3 axis = faces.axis_[crossed.region];
            // Rays from the eye cross the face's plane from the eye's side: into the region where
            // that is outside it (for rays outside all regions), else out of it (for rays in it).
            const double side = glm::dot(axis, views_[from].eye) - crossed.offset;
            if (side == 0) continue;
            const bool entering = (side > 0) != (crossed.inside > 0);
            if (views_[from].region != (entering ? -1 : crossed.region)) continue;
            const int region = entering ? crossed.region : -1;
            const double from_factor = views_[from].region >= 0 ? faces.factor_[views_[from].region] : 0;
            const double to_factor = region >= 0 ? faces.factor_[region] : 0;
            Seen& seen = views_[count_];
            seen.eye = PrimaryVisibility::eye_beyond(views_[from].eye, from_factor, to_factor, axis, crossed.offset);
            seen.region = region, seen.depth = views_[from].depth + 1, seen.next.clear();
            PrimaryVisibility::Eye beyond = eye;
            beyond.origin = glm::vec3(seen.eye);
            beyond.warp = glm::mat3(glm::dmat3(1) + to_factor * glm::outerProduct(axis, axis));
            const double away = side > 0 ? -1 : 1;
            const PrimaryVisibility::Start start{away * axis, away * crossed.offset, entering ? int(crossed.geometry) : -1};
            visibility.prepare(beyond, seen.view, &start);
            if (!seen.view.serves()) continue;
            views_[from].next.push_back({face, count_++});
        }
    }
}

int EyeViews::beyond(const SquareFaces& faces, int view, const PacketHits& hits, std::uint32_t lanes) const {
    if (view < 0 || view >= count_ || lanes == 0) return -1;
    const int first = std::countr_zero(lanes);
    const unsigned geometry = hits.geometry[first];
    if (geometry >= faces.first_triangle_.size()) return -1;  // the sky
    const int* face_of = &faces.face_of_[faces.first_triangle_[geometry]];
    const int face = face_of[hits.primitive[first]];
    if (face < 0) return -1;
    for (std::uint32_t rest = lanes; rest; rest &= rest - 1) {
        const int k = std::countr_zero(rest);
        if (hits.geometry[k] != geometry || face_of[hits.primitive[k]] != face) return -1;
    }
    for (const Beyond& next : views_[view].next)
        if (next.face == face) return next.view;
    return -1;
}

}  // namespace bolyai
