// Double-precision queries of moving points and spheres against triangles, for bodies.
#pragma once

#include <optional>

#include <glm/glm.hpp>

namespace bolyai {

struct Triangle {
    glm::dvec3 a, b, c;
};

// Where the ray origin + t*direction crosses the triangle, for t in (t_min, t_max].
std::optional<double> ray_triangle(const glm::dvec3& origin, const glm::dvec3& direction, const Triangle& triangle,
                                   double t_min, double t_max);

glm::dvec3 closest_point_on_triangle(const glm::dvec3& p, const Triangle& triangle);

struct SweepHit {
    double t;           // distance along the unit direction at first contact
    glm::dvec3 normal;  // unit, from the contact point on the triangle towards the sphere's centre
};

// First contact of a sphere of the given radius whose centre moves from centre along the unit
// direction by at most length. A sphere that already touches the triangle reports t = 0 if it
// moves towards it (and nothing if it moves away, so bodies can always back out).
std::optional<SweepHit> sweep_sphere_triangle(const glm::dvec3& centre, const glm::dvec3& direction, double length,
                                              double radius, const Triangle& triangle);

}  // namespace bolyai
