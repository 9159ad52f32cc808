#include "space/sweep.h"

#include <algorithm>
#include <cmath>

namespace bolyai {

std::optional<double> ray_triangle(const glm::dvec3& origin, const glm::dvec3& direction, const Triangle& tri,
                                   double t_min, double t_max) {
    // Moller-Trumbore; edges count as inside so that a path across a shared edge is never lost.
    glm::dvec3 e1 = tri.b - tri.a, e2 = tri.c - tri.a;
    glm::dvec3 p = glm::cross(direction, e2);
    double det = glm::dot(e1, p);
    if (det == 0) return std::nullopt;
    glm::dvec3 s = origin - tri.a;
    double u = glm::dot(s, p) / det;
    if (u < 0 || u > 1) return std::nullopt;
    glm::dvec3 q = glm::cross(s, e1);
    double v = glm::dot(direction, q) / det;
    if (v < 0 || u + v > 1) return std::nullopt;
    double t = glm::dot(e2, q) / det;
    if (t <= t_min || t > t_max) return std::nullopt;
    return t;
}

glm::dvec3 closest_point_on_triangle(const glm::dvec3& p, const Triangle& tri) {
    // Ericson, Real-Time Collision Detection 5.1.5: which Voronoi region of the triangle p is in.
    const glm::dvec3 &a = tri.a, &b = tri.b, &c = tri.c;
    glm::dvec3 ab = b - a, ac = c - a, ap = p - a;
    double d1 = glm::dot(ab, ap), d2 = glm::dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return a;
    glm::dvec3 bp = p - b;
    double d3 = glm::dot(ab, bp), d4 = glm::dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return b;
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
    glm::dvec3 cp = p - c;
    double d5 = glm::dot(ab, cp), d6 = glm::dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return c;
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    double denominator = 1 / (va + vb + vc);
    return a + ab * (vb * denominator) + ac * (vc * denominator);
}

namespace {

// Smallest t in [0, t_max] where |origin + t*direction - centre| = radius, moving inwards.
std::optional<double> ray_sphere_entry(const glm::dvec3& origin, const glm::dvec3& direction, const glm::dvec3& centre,
                                       double radius, double t_max) {
    glm::dvec3 m = origin - centre;
    double b = glm::dot(m, direction), c = glm::dot(m, m) - radius * radius;
    if (b >= 0) return std::nullopt;  // moving away from (or tangent to) it
    double discriminant = b * b - c;
    if (discriminant < 0) return std::nullopt;
    double t = -b - std::sqrt(discriminant);
    if (t < 0 || t > t_max) return std::nullopt;
    return t;
}

// Entry into the infinite cylinder of the given radius around the edge p->q, where the contact
// lies between p and q.
std::optional<double> ray_edge_cylinder_entry(const glm::dvec3& origin, const glm::dvec3& direction, const glm::dvec3& p,
                                              const glm::dvec3& q, double radius, double t_max) {
    glm::dvec3 edge = q - p;
    double edge_length2 = glm::dot(edge, edge);
    glm::dvec3 m = origin - p;
    // Remove the components along the edge; what is left is a 2D circle problem.
    glm::dvec3 d_perp = direction - edge * (glm::dot(direction, edge) / edge_length2);
    glm::dvec3 m_perp = m - edge * (glm::dot(m, edge) / edge_length2);
    double a = glm::dot(d_perp, d_perp);
    if (a == 0) return std::nullopt;  // moving parallel to the edge: vertices and faces decide
    double b = glm::dot(m_perp, d_perp), c = glm::dot(m_perp, m_perp) - radius * radius;
    if (b >= 0) return std::nullopt;
    double discriminant = b * b - a * c;
    if (discriminant < 0) return std::nullopt;
    double t = (-b - std::sqrt(discriminant)) / a;
    if (t < 0 || t > t_max) return std::nullopt;
    double along = glm::dot(m + direction * t, edge) / edge_length2;
    if (along < 0 || along > 1) return std::nullopt;
    return t;
}

}  // namespace

std::optional<SweepHit> sweep_sphere_triangle(const glm::dvec3& centre, const glm::dvec3& direction, double length,
                                              double radius, const Triangle& tri) {
    // Already touching: contact now if moving further in.
    glm::dvec3 closest = closest_point_on_triangle(centre, tri);
    glm::dvec3 away = centre - closest;
    double distance = glm::length(away);
    if (distance < radius) {
        glm::dvec3 normal = distance > 0 ? away / distance : glm::normalize(glm::cross(tri.b - tri.a, tri.c - tri.a));
        if (distance == 0 && glm::dot(normal, direction) > 0) normal = -normal;
        // Sliding along the surface leaves a normal component at rounding level; only motion
        // clearly into it is a contact.
        constexpr double kTangential = 1e-9;
        if (glm::dot(normal, direction) >= -kTangential) return std::nullopt;
        return SweepHit{0, normal};
    }

    std::optional<double> best;
    auto consider = [&](std::optional<double> t) {
        if (t && (!best || *t < *best)) best = t;
    };
    // The face: the plane pushed out by the radius towards the centre.
    glm::dvec3 n = glm::normalize(glm::cross(tri.b - tri.a, tri.c - tri.a));
    double side = glm::dot(centre - tri.a, n);
    if (side < 0) n = -n, side = -side;
    double approach = glm::dot(direction, n);
    if (approach < 0) {
        double t = (side - radius) / -approach;
        if (t >= 0 && t <= length) {
            glm::dvec3 contact = centre + direction * t - n * radius;
            // The contact lies in the plane up to rounding: inside the triangle if its distance
            // to it is at that level too (the edges and corners below handle the rest).
            constexpr double kRounding = 1e-9;
            if (glm::length(closest_point_on_triangle(contact, tri) - contact) <= kRounding * (radius + glm::length(contact)))
                consider(t);
        }
    }
    // Edges and vertices catch what the face misses.
    const glm::dvec3 corners[3] = {tri.a, tri.b, tri.c};
    for (int i = 0; i < 3; ++i) {
        consider(ray_edge_cylinder_entry(centre, direction, corners[i], corners[(i + 1) % 3], radius, length));
        consider(ray_sphere_entry(centre, direction, corners[i], radius, length));
    }
    if (!best) return std::nullopt;
    glm::dvec3 at = centre + direction * *best;
    glm::dvec3 contact_normal = at - closest_point_on_triangle(at, tri);
    double contact_distance = glm::length(contact_normal);
    return SweepHit{*best, contact_distance > 0 ? contact_normal / contact_distance : n};
}

}  // namespace bolyai
