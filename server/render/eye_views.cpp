#include "render/eye_views.h"

#include <bit>
#include <cmath>

#include "scene/mesh.h"
#include "space/laws.h"

namespace bolyai {
namespace {

// Views beyond views beyond the eye's: a tunnel's inside, and what lies past its far end; a
// portal seen through a portal.
constexpr int kMaxDepth = 2;

}  // namespace

ViewFaces::ViewFaces(const Scene& scene, const RayScene& rays) {
    factor_.assign(scene.regions.size(), 0), axis_.assign(scene.regions.size(), glm::dvec3(0));
    bool bent = false;  // whether any warped region bends light
    for (std::size_t r = 0; r < scene.regions.size(); ++r) {
        if (!scene.regions[r].warps_light()) continue;
        const Warp<double> warp(scene.regions[r].warped);
        factor_[r] = warp.factor, axis_[r] = glm::normalize(warp.axis);
        bent = true;
    }
    // The face of geometry g in the plane normal . x = offset, added if new. A portal's triangles
    // in one plane may give normals and offsets a few roundings apart (less than the start
    // plane's tolerance, PrimaryVisibility::kStartPlaneTolerance).
    auto face_in = [&](unsigned g, const glm::dvec3& normal, double offset) {
        auto same = [&](const Face& face) {
            return face.geometry == g && glm::dot(face.normal, normal) >= 1 - 1e-12 &&
                   std::abs(face.offset - offset) <= 1e-9 * (1 + std::abs(offset));
        };
        int face = 0;
        while (face < int(faces_.size()) && !same(faces_[face])) ++face;
        if (face == int(faces_.size())) faces_.push_back({g, -1, normal, offset, 0, {}, {}});
        return face;
    };
    for (unsigned g = 0; g < rays.geometry_count(); ++g) {
        const Surface& surface = rays.surface(g);
        first_triangle_.push_back(int(face_of_.size()));
        face_of_.insert(face_of_.end(), surface.mesh->triangles.size(), -1);
        const TriangleMesh& mesh = *surface.mesh;
        auto corner = [&](std::size_t t, int c) { return glm::dvec3(mesh.positions[mesh.triangles[t][c]]); };
        if (surface.kind == SurfaceKind::Region && scene.regions[surface.index].warps_light()) {
            const int region = surface.index;
            const glm::dvec3 axis = axis_[region];
            const Bounds bounds = mesh_bounds(mesh);
            const double centre = glm::dot(axis, (glm::dvec3(bounds.min) + glm::dvec3(bounds.max)) / 2.0);
            for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
                const double a = glm::dot(axis, corner(t, 0)), b = glm::dot(axis, corner(t, 1)), c = glm::dot(axis, corner(t, 2));
                // Square to the axis: its corners at one distance along it (exactly, as a box's
                // are; a face square only up to rounding would give its rays eyes a hair apart).
                if (a != b || a != c) continue;
                const int face = face_in(g, axis, a);
                faces_[face].region = region, faces_[face].inside = centre > a ? 1.0 : -1.0;
                face_of_[first_triangle_[g] + t] = face;
            }
        } else if (surface.kind == SurfaceKind::Portal && !bent) {
            const Portal& portal = scene.portals[surface.index];
            for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
                const glm::dvec3 normal = glm::normalize(glm::cross(corner(t, 1) - corner(t, 0), corner(t, 2) - corner(t, 0)));
                const int face = face_in(g, normal, glm::dot(normal, corner(t, 0)));
                faces_[face].map = portal.transform;
                for (int c = 0; c < 3; ++c) faces_[face].exit.push_back(portal.transform.apply_point(corner(t, c)));
                face_of_[first_triangle_[g] + t] = face;
            }
        }
    }
}

void EyeViews::prepare(const PrimaryVisibility& visibility, const ViewFaces& faces, const PrimaryVisibility::Eye& eye,
                       int eye_region) {
    constexpr int kMaxViews = 8;
    if (views_.size() < kMaxViews) views_.resize(kMaxViews);
    views_[0].eye = glm::dvec3(eye.origin), views_[0].scale = 1, views_[0].region = eye_region, views_[0].depth = 0;
    views_[0].next.clear();
    visibility.prepare(eye, views_[0].view);
    PrimaryVisibility::Eye eyes[kMaxViews];  // as each view was prepared
    eyes[0] = eye;
    count_ = 1;
    if (!views_[0].view.serves()) return;
    for (int from = 0; from < count_; ++from) {
        if (views_[from].depth == kMaxDepth) continue;
        for (int face = 0; face < int(faces.faces_.size()) && count_ < kMaxViews; ++face) {
            const ViewFaces::Face& crossed = faces.faces_[face];
            // Rays from the eye cross the face's plane from the eye's side, if the view shows it.
            const double side = glm::dot(crossed.normal, views_[from].eye) - crossed.offset;
            if (side == 0 || !visibility.shows(views_[from].view, crossed.geometry)) continue;
            const double away = side > 0 ? -1 : 1;
            Seen& seen = views_[count_];
            PrimaryVisibility::Eye& beyond = eyes[count_];
            beyond = eyes[from];
            seen.depth = views_[from].depth + 1, seen.next.clear();
            if (crossed.region >= 0) {
                // Into the region where the eye's side is outside it (for rays outside all
                // regions), else out of it (for rays in it).
                const bool entering = (side > 0) != (crossed.inside > 0);
                if (views_[from].region != (entering ? -1 : crossed.region)) continue;
                const int region = entering ? crossed.region : -1;
                const double from_factor = views_[from].region >= 0 ? faces.factor_[views_[from].region] : 0;
                const double to_factor = region >= 0 ? faces.factor_[region] : 0;
                const glm::dvec3 axis = crossed.normal;
                seen.eye = PrimaryVisibility::eye_beyond(views_[from].eye, from_factor, to_factor, axis, crossed.offset);
                seen.scale = 1, seen.region = region;
                beyond.origin = glm::vec3(seen.eye);
                beyond.warp = glm::mat3(glm::dmat3(1) + to_factor * glm::outerProduct(axis, axis));
                const PrimaryVisibility::Start start{away * axis, away * crossed.offset, entering ? int(crossed.geometry) : -1, {}};
                visibility.prepare(beyond, seen.view, &start);
            } else {
                if (views_[from].region >= 0) continue;  // no portal faces where regions bend light
                const Similarity& map = crossed.map;
                seen.eye = map.apply_point(views_[from].eye);
                seen.scale = float(map.scale), seen.region = -1;
                beyond.origin = glm::vec3(seen.eye);
                beyond.to_world = glm::mat3(glm::mat3_cast(map.rotation) * glm::dmat3(eyes[from].to_world));
                const glm::dvec3 normal = map.rotation * (away * crossed.normal);
                const PrimaryVisibility::Start start{normal, glm::dot(normal, crossed.exit[0]), -1, crossed.exit};
                visibility.prepare(beyond, seen.view, &start);
            }
            if (!seen.view.serves()) continue;
            views_[from].next.push_back({face, count_++});
        }
    }
}

int EyeViews::beyond(const ViewFaces& faces, int view, const PacketHits& hits, LaneMask lanes) const {
    if (view < 0 || view >= count_ || lanes == 0) return -1;
    const int first = std::countr_zero(lanes);
    const unsigned geometry = hits.geometry[first];
    if (geometry >= faces.first_triangle_.size()) return -1;  // the sky
    const int* face_of = &faces.face_of_[faces.first_triangle_[geometry]];
    const int face = face_of[hits.primitive[first]];
    if (face < 0) return -1;
    for (LaneMask rest = lanes; rest; rest &= rest - 1) {
        const int k = std::countr_zero(rest);
        if (hits.geometry[k] != geometry || face_of[hits.primitive[k]] != face) return -1;
    }
    for (const Beyond& next : views_[view].next)
        if (next.face == face) return next.view;
    return -1;
}

}  // namespace bolyai
