// The four elements' laws, each written once (SPEC section 3). Rays, the reference path and
// bodies all call these; T is float for interactive rays and double for bodies and references.
#pragma once

#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "scene/scene.h"

namespace bolyai {

template <typename T>
using Vec3 = glm::vec<3, T>;
template <typename T>
using Quat = glm::qua<T>;

// Portal (3.1): a state crossing the surface at H continues from M(H), its directions turned by
// R and its length unit multiplied by k (so is any remaining distance measured in world units).
template <typename T>
Vec3<T> portal_point(const Similarity& m, const Vec3<T>& h) {
    return Vec3<T>(m.apply_point(glm::dvec3(h)));
}
template <typename T>
Vec3<T> portal_direction(const Similarity& m, const Vec3<T>& d) {
    return Vec3<T>(m.rotation * glm::dvec3(d));
}
inline glm::dquat portal_orientation(const Similarity& m, const glm::dquat& q) { return glm::normalize(m.rotation * q); }
inline double portal_scale(const Similarity& m, double s) { return m.scale * s; }

// Warped region (3.2): inside, a state with intended direction r moves along W r per unit of
// intended distance, W = I + sigma*i*a*a^T. Leaving, it resumes r.
// The region's constants in T, worked out once, so that loops over many rays stay in T.
template <typename T>
struct Warp {
    T factor;  // sigma * i
    Vec3<T> axis;
    explicit Warp(const WarpedRegion& w) : factor((w.compressed ? T(1) : T(-1)) * T(w.intensity)), axis(w.axis) {}
    // On components, which GCC vectorises in loops over rays where it would keep vectors in
    // memory; the static form for a warp whose constants a loop gathers lane by lane.
    static void apply(T factor, T ax, T ay, T az, T x, T y, T z, T& wx, T& wy, T& wz) {
        const T along = factor * (ax * x + ay * y + az * z);
        wx = x + along * ax, wy = y + along * ay, wz = z + along * az;
    }
    void apply(T x, T y, T z, T& wx, T& wy, T& wz) const { apply(factor, axis.x, axis.y, axis.z, x, y, z, wx, wy, wz); }
    Vec3<T> operator()(const Vec3<T>& r) const {
        Vec3<T> w;
        apply(r.x, r.y, r.z, w.x, w.y, w.z);
        return w;
    }
};
template <typename T>
Vec3<T> warped_velocity(const WarpedRegion& w, const Vec3<T>& r) {
    return Warp<T>(w)(r);
}

// Scaling region (3.3): moving by axial distance d = a.displacement multiplies the scale by
// f^(d/L). Exponents add, so any sequence of passes composes exactly.
inline double scaling_log_rate(const ScalingRegion& r) { return std::log(r.final_size) / r.length; }
inline double scale_after(const ScalingRegion& r, double s, double axial_distance) {
    return s * std::exp(scaling_log_rate(r) * axial_distance);
}

// Rotating region (3.4): moving by axial distance d turns the body by theta*d/L about its own
// axis b (applied in the body frame, the frame without pitch).
inline double rotation_rate(const RotatingRegion& r) { return glm::radians(r.angle_deg) / r.length; }
inline glm::dquat turn_after(const RotatingRegion& r, const glm::dquat& body, double axial_distance) {
    return glm::normalize(body * glm::angleAxis(rotation_rate(r) * axial_distance, r.body_axis));
}

// The rotating regions a state is in, in the order their turns apply (entered, or by the scene's
// order where it starts or comes out of a portal). More at one point than kMax is more than any
// scene has: a light path that would enter more ends exhausted.
struct TurningRegions {
    static constexpr int kMax = 8;
    int count = 0;
    int index[kMax];
    bool contains(int region) const { return std::find(index, index + count, region) != index + count; }
    bool add(int region) { return contains(region) || (count < kMax && (index[count++] = region, true)); }
    void remove(int region) { count = int(std::remove(index, index + count, region) - index); }
};

// Light obeys the same law: a light path carries the state of a flying body looking along it, a
// frame without pitch (body space: x right, y up, looking down -z) and a pitch above its
// horizontal plane, and inside rotating regions that frame turns as a body's does.
struct LookingFrame {
    glm::dquat frame{1, 0, 0, 0};
    double pitch = 0;  // radians

    // The frame whose up axis is up (unit) and whose forward axis is direction's horizontal part.
    static LookingFrame along(const glm::dvec3& direction, const glm::dvec3& up) {
        const double rise = std::clamp(glm::dot(direction, up), -1.0, 1.0);
        glm::dvec3 forward = direction - rise * up;
        // Straight up or down, any horizontal axis is forward (a body never looks so: its pitch
        // stops short of 90 degrees).
        if (glm::dot(forward, forward) < 1e-24) forward = glm::cross(up, std::abs(up.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1));
        forward = glm::normalize(forward);
        const glm::dmat3 axes(glm::cross(forward, up), up, -forward);
        return {glm::normalize(glm::quat_cast(axes)), std::asin(rise)};
    }
    static glm::dvec3 looking(double pitch) { return {0, std::sin(pitch), -std::cos(pitch)}; }  // in the frame
    glm::dvec3 direction() const { return frame * looking(pitch); }
    glm::dvec3 up() const { return frame * glm::dvec3(0, 1, 0); }
};

}  // namespace bolyai
