#include "render/primary_visibility.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "scene/mesh.h"
#include "space/sweep.h"
#include "util/lane_select.h"

namespace bolyai {
PrimaryVisibility::PrimaryVisibility(const RayScene& rays) {
    std::size_t triangles = 0;
    for (unsigned g = 0; g < rays.geometry_count(); ++g) triangles += rays.surface(g).mesh->triangles.size();
    if (triangles > kMaxTriangles) return;
    for (unsigned g = 0; g < rays.geometry_count(); ++g) {
        const TriangleMesh& mesh = *rays.surface(g).mesh;
        const int winding = convex_winding(mesh);
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            convex_winding_.push_back(winding);
            for (int corner = 0; corner < 3; ++corner) corners_.push_back(mesh.positions[mesh.triangles[t][corner]]);
            geometry_.push_back(g);
            primitive_.push_back(unsigned(t));
        }
    }
}

glm::dvec3 PrimaryVisibility::eye_beyond(const glm::dvec3& eye, double from_factor, double to_factor, const glm::dvec3& axis,
                                         double offset) {
    // The line eye + t (d + f (a.d) a) crosses the plane at t (a.d) = (offset - a.eye) / (1 + f),
    // the same for every d; from there eye' + t (d + f' (a.d) a) passes the same point if
    // eye' = eye + t (a.d) (f - f') a.
    return eye + (offset - glm::dot(axis, eye)) * (from_factor - to_factor) / (1 + from_factor) * axis;
}

// A triangle of the scene as the eye sees it, while a view is prepared: the packets its image
// overlaps, its edge normals and det relative to the eye, and the least distance at which a ray
// can meet it.
struct PrimaryVisibility::Projected {
    std::int32_t triangle, first_column, last_column, first_strip, last_strip;
    glm::dvec3 n0, n1, n2;
    double det, nearest;
};

void PrimaryVisibility::prepare(const Eye& eye, View& view, const Start* start) const {
    view.serves_ = serves() && glm::determinant(glm::dmat3(eye.warp)) > 0;
    view.seen_.clear(), view.first_column_.clear(), view.last_column_.clear();
    if (!view.serves_) return;
    thread_local std::vector<Projected> seen;
    // Per geometry: whether the eye is outside its convex solid (if it is one), on the outer side
    // of one of its triangles' planes.
    thread_local std::vector<char> outside;
    project_triangles(eye, start, seen, outside);
    if (start) outside_at_start(*start, outside);
    std::erase_if(seen, [&](const Projected& triangle) {
        return outside[geometry_[triangle.triangle]] && convex_winding_[triangle.triangle] * triangle.det > 0;
    });
    std::sort(seen.begin(), seen.end(), [](const Projected& a, const Projected& b) {
        return a.nearest < b.nearest || (a.nearest == b.nearest && a.triangle < b.triangle);
    });
    list(seen, (eye.height + kPacketSide - 1) / kPacketSide, view);
}

void PrimaryVisibility::project_triangles(const Eye& eye, const Start* start, std::vector<Projected>& seen,
                                          std::vector<char>& outside) const {
    const glm::dmat3 warp(eye.warp);
    // A point's camera-space position: the direction that reaches it, unwarped and turned back
    // into the camera's frame, whose projection is the pixel its ray passes.
    const glm::dmat3 to_camera = glm::transpose(glm::dmat3(eye.to_world)) * glm::inverse(warp);
    const double width = eye.width, height = eye.height, aspect = width / height, tan_half_fov = eye.tan_half_fov;
    const int columns = (eye.width + kPacketSide - 1) / kPacketSide, strips = (eye.height + kPacketSide - 1) / kPacketSide;
    seen.clear();
    outside.assign(std::size_t(geometry_.back()) + 1, 0);
    const glm::dvec3 origin(eye.origin);
    for (std::size_t i = 0; i < geometry_.size(); ++i) {
        const glm::dvec3 a = glm::dvec3(corners_[3 * i]) - origin, b = glm::dvec3(corners_[3 * i + 1]) - origin,
                         c = glm::dvec3(corners_[3 * i + 2]) - origin;
        const glm::dvec3 n0 = glm::cross(b, c), n1 = glm::cross(c, a), n2 = glm::cross(a, b);
        const double det = glm::dot(a, n0);
        // det = (a - eye).((b - a) x (c - a)): < 0 where the eye is in front of the triangle.
        if (convex_winding_[i] * det < 0) outside[geometry_[i]] = 1;
        if (det == 0) continue;  // the eye in the triangle's plane: no ray meets it
        if (start) {
            // A triangle in the plane, up to rounding (a portal's twin at its exit, mapped there in
            // float), can only be met where the rays start, which their paths skip.
            const double slack = kStartPlaneTolerance * (1 + std::abs(start->offset));
            auto beyond = [&](int corner) {
                return glm::dot(start->normal, glm::dvec3(corners_[3 * i + corner])) > start->offset + slack;
            };
            if (!beyond(0) && !beyond(1) && !beyond(2)) continue;
        }
        // Its image in packets: its corners' projections, a pixel more (for rounding and the
        // samples' jitter within their pixels). Where it reaches behind the eye, the part in front
        // runs off to infinity towards where its edges cross the eye's plane.
        double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
        const glm::dvec3 in_camera[3] = {to_camera * a, to_camera * b, to_camera * c};
        bool in_front = false;
        for (int corner = 0; corner < 3; ++corner) {
            const glm::dvec3& q = in_camera[corner];
            const double depth = -q.z;
            if (depth <= 0) continue;
            in_front = true;
            const double x = width / 2 * (1 + q.x / (depth * aspect * tan_half_fov));
            const double y = height / 2 * (1 - q.y / (depth * tan_half_fov));
            x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
            for (int other : {(corner + 1) % 3, (corner + 2) % 3}) {
                const glm::dvec3& behind = in_camera[other];
                if (-behind.z > 0) continue;
                // Points of the edge just in front of where it crosses the eye's plane project
                // ever farther out in the direction of the crossing.
                const glm::dvec3 crossing = q + (behind - q) * (depth / (depth + behind.z));
                if (crossing.x >= 0) x1 = std::numeric_limits<double>::infinity();
                if (crossing.x <= 0) x0 = -std::numeric_limits<double>::infinity();
                if (crossing.y >= 0) y0 = -std::numeric_limits<double>::infinity();
                if (crossing.y <= 0) y1 = std::numeric_limits<double>::infinity();
            }
        }
        if (!in_front) continue;
        auto packets = [&](double from, double to, int count, std::int32_t& first, std::int32_t& last) {
            // Compared before they become integers: a corner near the eye's plane projects far off the image.
            const double lowest = std::max(0.0, std::floor((from - 1) / kPacketSide));
            const double highest = std::min(double(count - 1), std::floor((to + 1) / kPacketSide));
            if (lowest > highest) return false;
            first = std::int32_t(lowest), last = std::int32_t(highest);
            return true;
        };
        Projected triangle{std::int32_t(i), 0, 0, 0, 0, n0, n1, n2, det, 0};
        if (!packets(x0, x1, columns, triangle.first_column, triangle.last_column) ||
            !packets(y0, y1, strips, triangle.first_strip, triangle.last_strip))
            continue;
        // No nearer than its point nearest the eye; a tenth less, for the rays' rounding.
        triangle.nearest = 0.9 * glm::length(closest_point_on_triangle(glm::dvec3(0), {a, b, c}));
        seen.push_back(triangle);
    }
}

void PrimaryVisibility::outside_at_start(const Start& start, std::vector<char>& outside) const {
    if (start.area.empty()) {
        for (std::size_t g = 0; g < outside.size(); ++g) outside[g] = int(g) != start.inside_geometry;
        return;
    }
    std::fill(outside.begin(), outside.end(), 0);
    for (std::size_t i = 0; i < geometry_.size(); ++i) {
        if (convex_winding_[i] == 0 || outside[geometry_[i]]) continue;
        const glm::dvec3 a(corners_[3 * i]), b(corners_[3 * i + 1]), c(corners_[3 * i + 2]);
        const glm::dvec3 outwards = double(convex_winding_[i]) * glm::cross(b - a, c - a);
        if (std::all_of(start.area.begin(), start.area.end(), [&](const glm::dvec3& p) { return glm::dot(outwards, p - a) > 0; }))
            outside[geometry_[i]] = 1;
    }
}

void PrimaryVisibility::list(const std::vector<Projected>& seen, int strips, View& view) const {
    for (const Projected& triangle : seen) {
        const glm::dvec3 sign(triangle.det > 0 ? 1 : -1), n0 = sign * triangle.n0, n1 = sign * triangle.n1, n2 = sign * triangle.n2;
        auto slack = [](const glm::dvec3& n) { return float(kEdgeTolerance * glm::length(n)); };
        view.seen_.push_back({float(n0.x), float(n0.y), float(n0.z), float(n1.x), float(n1.y), float(n1.z), float(n2.x),
                              float(n2.y), float(n2.z), slack(n0), slack(n1), slack(n2), float(std::abs(triangle.det)),
                              float((triangle.det < 0 ? 1 : -1) / glm::length(n0 + n1 + n2)), float(triangle.nearest),
                              triangle.triangle});
        view.first_column_.push_back(triangle.first_column), view.last_column_.push_back(triangle.last_column);
    }
    // Strip lists in the same order, nearest first.
    view.strip_start_.assign(std::size_t(strips) + 1, 0);
    for (const Projected& triangle : seen)
        for (int s = triangle.first_strip; s <= triangle.last_strip; ++s) ++view.strip_start_[s + 1];
    for (int s = 0; s < strips; ++s) view.strip_start_[s + 1] += view.strip_start_[s];
    view.strip_triangles_.resize(std::size_t(view.strip_start_[strips]));
    thread_local std::vector<std::int32_t> filled;
    filled.assign(view.strip_start_.begin(), view.strip_start_.end() - 1);
    for (std::size_t index = 0; index < seen.size(); ++index)
        for (int s = seen[index].first_strip; s <= seen[index].last_strip; ++s)
            view.strip_triangles_[filled[s]++] = std::int32_t(index);
}

bool PrimaryVisibility::shows(const View& view, unsigned geometry) const {
    return std::any_of(view.seen_.begin(), view.seen_.end(), [&](const View::Seen& seen) { return geometry_[seen.triangle] == geometry; });
}

int PrimaryVisibility::overlapping(const View& view, int bx, int by, std::int32_t* candidates) const {
    const int strip = by / kPacketSide, column = bx / kPacketSide;
    int count = 0;
    for (int s = view.strip_start_[strip]; s < view.strip_start_[strip + 1]; ++s) {
        const std::int32_t seen = view.strip_triangles_[s];
        if (view.first_column_[seen] > column || view.last_column_[seen] < column) continue;
        if (count == kMaxCandidates) return -1;
        candidates[count++] = seen;
    }
    return count;
}

bool PrimaryVisibility::intersect(const View& view, int bx, int by, const int* valid, const float* dx, const float* dy,
                                  const float* dz, PacketHits& hits, const float* t_min) const {
    std::int32_t candidates[kMaxCandidates];
    const int count = overlapping(view, bx, by, candidates);
    if (count < 0) return false;
    constexpr float kInfinity = std::numeric_limits<float>::infinity();
    // Lanes left out start met at -infinity: nothing is nearer, and they hold up no early end.
    alignas(64) float nearest_t[kLanes], nearest_u[kLanes], nearest_v[kLanes], nearest_facing[kLanes];
    // Distances are compared along unit directions, so that they can be bounded by the
    // triangles' distances from the eye; t is returned in units of the direction given.
    alignas(64) float ux[kLanes], uy[kLanes], uz[kLanes], per_speed[kLanes], beyond[kLanes];
    constexpr std::int32_t kNone = std::numeric_limits<std::int32_t>::max();  // above every triangle's index
    alignas(64) std::int32_t nearest_triangle[kLanes];
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k) {
        nearest_t[k] = valid[k] ? kInfinity : -kInfinity, nearest_u[k] = nearest_v[k] = nearest_facing[k] = 0;
        nearest_triangle[k] = kNone;
        per_speed[k] = 1 / std::sqrt(dx[k] * dx[k] + dy[k] * dy[k] + dz[k] * dz[k]);
        ux[k] = dx[k] * per_speed[k], uy[k] = dy[k] * per_speed[k], uz[k] = dz[k] * per_speed[k];
        beyond[k] = t_min ? t_min[k] / per_speed[k] : 0;
    }
    // Each half of the packet (a vector register of lanes) goes through the candidates on its
    // own: its state fits in registers, and it stops as soon as its own rays are done.
    constexpr int kHalf = kLanes / 2;
    for (int half = 0; half < kLanes; half += kHalf) {
        bool any_valid = false;
        for (int k = half; k < half + kHalf; ++k) any_valid = any_valid || valid[k];
        for (int c = 0; c < count && any_valid; ++c) {
            const View::Seen& triangle = view.seen_[candidates[c]];
            float farthest = -kInfinity;
            #pragma omp simd reduction(max : farthest)
            for (int k = half; k < half + kHalf; ++k) {
                // det times alpha, beta, gamma: all >= 0 inside the triangle's cone.
                const float s0 = triangle.n0x * ux[k] + triangle.n0y * uy[k] + triangle.n0z * uz[k];
                const float s1 = triangle.n1x * ux[k] + triangle.n1y * uy[k] + triangle.n1z * uz[k];
                const float s2 = triangle.n2x * ux[k] + triangle.n2y * uy[k] + triangle.n2z * uz[k];
                const int inside = int(s0 >= -triangle.slack0) & int(s1 >= -triangle.slack1) & int(s2 >= -triangle.slack2);
                // Within the slack, a weight a hair below 0 counts as 0: u and v stay on the triangle.
                const float w0 = std::max(s0, 0.0f), w1 = std::max(s1, 0.0f), w2 = std::max(s2, 0.0f);
                const float sum = w0 + w1 + w2, per_sum = 1 / sum, t = triangle.det * per_sum;
                // The cosine of the ray's angle with its normal, < 0 from behind.
                const float facing = sum * triangle.per_normal;
                const int same = int(t <= nearest_t[k] * (1 + kSameDistance)) & int(t >= nearest_t[k] * (1 - kSameDistance));
                const int squarer = int(facing > nearest_facing[k]) |
                                    (int(facing == nearest_facing[k]) & int(triangle.triangle < nearest_triangle[k]));
                const int closer = (int(t < nearest_t[k]) & (same ^ 1)) | (same & squarer);
                const int nearer = -(inside & int(sum > 0) & int(t > beyond[k]) & closer);
                nearest_t[k] = pick(nearer, t, nearest_t[k]);
                nearest_u[k] = pick(nearer, w1 * per_sum, nearest_u[k]);
                nearest_v[k] = pick(nearer, w2 * per_sum, nearest_v[k]);
                nearest_facing[k] = pick(nearer, facing, nearest_facing[k]);
                nearest_triangle[k] = pick(nearer, triangle.triangle, nearest_triangle[k]);
                farthest = std::max(farthest, nearest_t[k]);
            }
            // The rest are no nearer than the next could be.
            if (c + 1 < count && farthest <= view.seen_[candidates[c + 1]].nearest) break;
        }
    }
    // In vector loops, into arrays of the function's own (GCC would not know that stores into
    // hits leave the scene's tables alone), copied out at once.
    const unsigned *geometry_of = geometry_.data(), *primitive_of = primitive_.data();
    alignas(64) unsigned met_geometry[kLanes], met_primitive[kLanes];
    alignas(64) float met_t[kLanes];
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k) {
        const int met = int(valid[k] != 0) & int(nearest_triangle[k] != kNone);
        const std::int32_t triangle = met ? nearest_triangle[k] : 0;
        met_geometry[k] = met ? geometry_of[triangle] : RTC_INVALID_GEOMETRY_ID;
        met_primitive[k] = met ? primitive_of[triangle] : RTC_INVALID_GEOMETRY_ID;
        met_t[k] = valid[k] ? nearest_t[k] * per_speed[k] : -kInfinity;
    }
    std::memcpy(hits.geometry, met_geometry, sizeof met_geometry);
    std::memcpy(hits.primitive, met_primitive, sizeof met_primitive);
    std::memcpy(hits.t, met_t, sizeof met_t);
    std::memcpy(hits.u, nearest_u, sizeof nearest_u);
    std::memcpy(hits.v, nearest_v, sizeof nearest_v);
    return true;
}

}  // namespace bolyai
