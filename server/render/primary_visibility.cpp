#include "render/primary_visibility.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "util/lane_select.h"

namespace bolyai {
PrimaryVisibility::PrimaryVisibility(const RayScene& rays) {
    std::size_t triangles = 0;
    for (unsigned g = 0; g < rays.geometry_count(); ++g) triangles += rays.surface(g).mesh->triangles.size();
    if (triangles > kMaxTriangles) return;
    for (unsigned g = 0; g < rays.geometry_count(); ++g) {
        const TriangleMesh& mesh = *rays.surface(g).mesh;
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            for (int corner = 0; corner < 3; ++corner) corners_.push_back(mesh.positions[mesh.triangles[t][corner]]);
            geometry_.push_back(g);
            primitive_.push_back(unsigned(t));
        }
    }
}

void PrimaryVisibility::prepare(const Eye& eye, View& view) const {
    const glm::dmat3 warp(eye.warp);
    view.serves_ = serves() && glm::determinant(warp) > 0;
    view.triangle_.clear();
    for (auto* values : {&view.n0x_, &view.n0y_, &view.n0z_, &view.n1x_, &view.n1y_, &view.n1z_, &view.n2x_, &view.n2y_,
                         &view.n2z_, &view.det_, &view.nearest_t_, &view.slack0_, &view.slack1_, &view.slack2_})
        values->clear();
    view.first_column_.clear(), view.last_column_.clear();
    if (!view.serves_) return;
    // A point's camera-space position: the direction that reaches it, unwarped and turned back
    // into the camera's frame, whose projection is the pixel its ray passes.
    const glm::dmat3 to_camera = glm::transpose(glm::dmat3(eye.to_world)) * glm::inverse(warp);
    // A ray covers at most this much distance per unit of t: its unit direction, warped (the
    // Frobenius norm bounds how far the warp stretches any unit vector).
    const double fastest = warp == glm::dmat3(1) ? 1 : std::sqrt(glm::dot(warp[0], warp[0]) + glm::dot(warp[1], warp[1]) + glm::dot(warp[2], warp[2]));
    const double width = eye.width, height = eye.height, aspect = width / height, tan_half_fov = eye.tan_half_fov;
    const int columns = (eye.width + kPacketSide - 1) / kPacketSide, strips = (eye.height + kPacketSide - 1) / kPacketSide;
    struct Seen {
        std::int32_t triangle, first_column, last_column, first_strip, last_strip;
        glm::dvec3 n0, n1, n2;
        double det, nearest_t;
    };
    thread_local std::vector<Seen> seen;
    seen.clear();
    const glm::dvec3 origin(eye.origin);
    for (std::size_t i = 0; i < geometry_.size(); ++i) {
        const glm::dvec3 a = glm::dvec3(corners_[3 * i]) - origin, b = glm::dvec3(corners_[3 * i + 1]) - origin,
                         c = glm::dvec3(corners_[3 * i + 2]) - origin;
        const glm::dvec3 n0 = glm::cross(b, c), n1 = glm::cross(c, a), n2 = glm::cross(a, b);
        const double det = glm::dot(a, n0);
        if (det == 0) continue;  // the eye in the triangle's plane: no ray meets it
        // Its image in packets: its corners' projections (a pixel more, for rounding and the
        // samples' jitter within their pixels), or all of it when it reaches behind the eye.
        double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
        int behind = 0;
        for (const glm::dvec3& corner : {a, b, c}) {
            const glm::dvec3 q = to_camera * corner;
            const double depth = -q.z;
            if (depth <= 0) {
                ++behind;
                continue;
            }
            const double x = width / 2 * (1 + q.x / (depth * aspect * tan_half_fov));
            const double y = height / 2 * (1 - q.y / (depth * tan_half_fov));
            x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
        }
        if (behind == 3) continue;
        auto packets = [&](double from, double to, int count, std::int32_t& first, std::int32_t& last) {
            if (behind > 0) {
                first = 0, last = count - 1;
                return true;
            }
            // Compared before they become integers: a corner near the eye's plane projects far off the image.
            const double lowest = std::max(0.0, std::floor((from - 1) / kPacketSide));
            const double highest = std::min(double(count - 1), std::floor((to + 1) / kPacketSide));
            if (lowest > highest) return false;
            first = std::int32_t(lowest), last = std::int32_t(highest);
            return true;
        };
        Seen triangle{std::int32_t(i), 0, 0, 0, 0, n0, n1, n2, det, 0};
        if (!packets(x0, x1, columns, triangle.first_column, triangle.last_column) ||
            !packets(y0, y1, strips, triangle.first_strip, triangle.last_strip))
            continue;
        // No nearer than its plane (whose normal is n0 + n1 + n2), and a ray covers that distance
        // no sooner than at its fastest; a tenth less, for the rays' rounding.
        triangle.nearest_t = 0.9 * std::abs(det) / glm::length(n0 + n1 + n2) / fastest;
        seen.push_back(triangle);
    }
    std::sort(seen.begin(), seen.end(), [](const Seen& a, const Seen& b) {
        return a.nearest_t < b.nearest_t || (a.nearest_t == b.nearest_t && a.triangle < b.triangle);
    });
    for (const Seen& triangle : seen) {
        const double sign = triangle.det > 0 ? 1 : -1;
        view.triangle_.push_back(triangle.triangle);
        auto add = [sign](const glm::dvec3& n, std::vector<float>& x, std::vector<float>& y, std::vector<float>& z) {
            x.push_back(float(sign * n.x)), y.push_back(float(sign * n.y)), z.push_back(float(sign * n.z));
        };
        add(triangle.n0, view.n0x_, view.n0y_, view.n0z_);
        add(triangle.n1, view.n1x_, view.n1y_, view.n1z_);
        add(triangle.n2, view.n2x_, view.n2y_, view.n2z_);
        view.det_.push_back(float(std::abs(triangle.det)));
        view.nearest_t_.push_back(float(triangle.nearest_t));
        view.slack0_.push_back(float(kEdgeTolerance * glm::length(triangle.n0)));
        view.slack1_.push_back(float(kEdgeTolerance * glm::length(triangle.n1)));
        view.slack2_.push_back(float(kEdgeTolerance * glm::length(triangle.n2)));
        view.first_column_.push_back(triangle.first_column), view.last_column_.push_back(triangle.last_column);
    }
    // Strip lists in the same order, nearest first.
    view.strip_start_.assign(std::size_t(strips) + 1, 0);
    for (const Seen& triangle : seen)
        for (int s = triangle.first_strip; s <= triangle.last_strip; ++s) ++view.strip_start_[s + 1];
    for (int s = 0; s < strips; ++s) view.strip_start_[s + 1] += view.strip_start_[s];
    view.strip_triangles_.resize(std::size_t(view.strip_start_[strips]));
    thread_local std::vector<std::int32_t> filled;
    filled.assign(view.strip_start_.begin(), view.strip_start_.end() - 1);
    for (std::size_t index = 0; index < seen.size(); ++index)
        for (int s = seen[index].first_strip; s <= seen[index].last_strip; ++s)
            view.strip_triangles_[filled[s]++] = std::int32_t(index);
}

bool PrimaryVisibility::intersect(const View& view, int bx, int by, const int* valid, const float* dx, const float* dy,
                                  const float* dz, PacketHits& hits) const {
    const int strip = by / kPacketSide, column = bx / kPacketSide;
    std::int32_t candidates[kMaxCandidates];
    int count = 0;
    for (int s = view.strip_start_[strip]; s < view.strip_start_[strip + 1]; ++s) {
        const std::int32_t seen = view.strip_triangles_[s];
        if (view.first_column_[seen] > column || view.last_column_[seen] < column) continue;
        if (count == kMaxCandidates) return false;
        candidates[count++] = seen;
    }
    constexpr float kInfinity = std::numeric_limits<float>::infinity();
    // Lanes left out start met at -infinity: nothing is nearer, and they hold up no early end.
    alignas(64) float nearest_t[kLanes], nearest_u[kLanes], nearest_v[kLanes], length[kLanes];
    constexpr std::int32_t kNone = std::numeric_limits<std::int32_t>::max();  // above every triangle's index
    alignas(64) std::int32_t nearest_triangle[kLanes];
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k) {
        nearest_t[k] = valid[k] ? kInfinity : -kInfinity, nearest_u[k] = nearest_v[k] = 0;
        nearest_triangle[k] = kNone;
        length[k] = std::sqrt(dx[k] * dx[k] + dy[k] * dy[k] + dz[k] * dz[k]);
    }
    for (int c = 0; c < count; ++c) {
        const std::int32_t seen = candidates[c], triangle = view.triangle_[seen];
        const float n0x = view.n0x_[seen], n0y = view.n0y_[seen], n0z = view.n0z_[seen];
        const float n1x = view.n1x_[seen], n1y = view.n1y_[seen], n1z = view.n1z_[seen];
        const float n2x = view.n2x_[seen], n2y = view.n2y_[seen], n2z = view.n2z_[seen];
        const float det = view.det_[seen], slack0 = view.slack0_[seen], slack1 = view.slack1_[seen], slack2 = view.slack2_[seen];
        float farthest = -kInfinity;
        #pragma omp simd reduction(max : farthest)
        for (int k = 0; k < kLanes; ++k) {
            // det times alpha, beta, gamma: all >= 0 inside the triangle's cone.
            const float s0 = n0x * dx[k] + n0y * dy[k] + n0z * dz[k];
            const float s1 = n1x * dx[k] + n1y * dy[k] + n1z * dz[k];
            const float s2 = n2x * dx[k] + n2y * dy[k] + n2z * dz[k];
            const int inside = int(s0 >= -slack0 * length[k]) & int(s1 >= -slack1 * length[k]) & int(s2 >= -slack2 * length[k]);
            // Within the slack, a weight a hair below 0 counts as 0: u and v stay on the triangle.
            const float w0 = std::max(s0, 0.0f), w1 = std::max(s1, 0.0f), w2 = std::max(s2, 0.0f);
            const float sum = w0 + w1 + w2, per_sum = 1 / sum, t = det * per_sum;
            const int same = int(t <= nearest_t[k] * (1 + kSameDistance)) & int(t >= nearest_t[k] * (1 - kSameDistance));
            const int closer = (int(t < nearest_t[k]) & (same ^ 1)) | (same & int(triangle < nearest_triangle[k]));
            const int nearer = -(inside & int(sum > 0) & closer);
            nearest_t[k] = pick(nearer, t, nearest_t[k]);
            nearest_u[k] = pick(nearer, w1 * per_sum, nearest_u[k]);
            nearest_v[k] = pick(nearer, w2 * per_sum, nearest_v[k]);
            nearest_triangle[k] = pick(nearer, triangle, nearest_triangle[k]);
            farthest = std::max(farthest, nearest_t[k]);
        }
        // The rest are no nearer than the next could be.
        if (c + 1 < count && farthest <= view.nearest_t_[candidates[c + 1]]) break;
    }
    for (int k = 0; k < kLanes; ++k) {
        const bool met = valid[k] && nearest_triangle[k] != kNone;
        const std::int32_t triangle = met ? nearest_triangle[k] : 0;
        hits.geometry[k] = met ? geometry_[triangle] : RTC_INVALID_GEOMETRY_ID;
        hits.primitive[k] = met ? primitive_[triangle] : RTC_INVALID_GEOMETRY_ID;
        hits.u[k] = nearest_u[k], hits.v[k] = nearest_v[k];
        hits.t[k] = valid[k] ? nearest_t[k] : -kInfinity;
    }
    return true;
}

}  // namespace bolyai
