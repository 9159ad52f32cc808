// What a frame's primary rays meet first, found without Embree in scenes of few triangles.
//
// Every primary ray leaves the eye. Seen from there, a triangle with corners a, b, c (relative to
// the eye) is the cone of directions d = alpha a + beta b + gamma c with alpha, beta, gamma >= 0,
// and by Cramer's rule alpha = d.(b x c) / det, beta = d.(c x a) / det, gamma = d.(a x b) / det,
// det = a.(b x c). The three edge normals and det depend on the eye alone, so they are worked out
// once per frame; a ray then costs three dot products per triangle, and meets the plane at
// t = 1 / (alpha + beta + gamma), with Embree's barycentrics u = beta t and v = gamma t.
//
// Watertight along edges and at corners, and the same on both sides of an edge at any scale: a
// ray within a few roundings of an edge (kEdgeTolerance) counts as inside the triangles on both
// sides (the normals, worked out in double and rounded, are exactly opposite there), and
// where two triangles are met at the same distance (within kSameDistance, as at their shared
// edge), the one the ray meets from the front rather than from behind, then the one it faces
// more squarely, then the one listed first in the scene is taken: the same whatever order the
// scene lists them in, and whether or not its solids are closed. Rays through pixel centres pass exactly
// through edges more often than chance suggests (the thesis scenes' round coordinates and the
// benchmark's paths put edges on pixel rows): left to rounding, which triangle they meet would
// change with the scene's scale and from one engine to another. Each packet tests only the triangles
// whose image (their corners projected, in pixels; where a triangle reaches behind the eye, what
// its front part projects to) overlaps it, listed per strip of packets, nearest first by their
// distance from the eye: once every ray has met something nearer than the rest could be, it stops.
// Of a convex solid seen from outside (a box, a warped region's boundary), only the triangles
// facing the eye are listed: a ray meets one of those first.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "space/ray_packet.h"
#include "space/ray_scene.h"
#include "util/lanes.h"

namespace bolyai {

class PrimaryVisibility {
public:
    // Beyond this many triangles the per-frame work and the packets' lists would outgrow Embree's
    // traversal: such scenes keep Embree for their primary rays.
    static constexpr std::size_t kMaxTriangles = 1024;
    // A packet whose image overlaps more triangles than this goes to Embree instead: beyond
    // about this many, testing them all costs more than Embree's traversal
    // (docs/decisions/0004-primary-visibility-without-embree.md).
    static constexpr int kMaxCandidates = 24;
    // An edge's dot product is within a few float roundings of the exact one, relative to the
    // sizes of its normal and of the direction (8 units in the last place).
    static constexpr float kEdgeTolerance = 1e-6f;
    // Distances along one ray to one point of two triangles agree to about this (ten times the
    // roundings of t = det / sum).
    static constexpr float kSameDistance = 1e-5f;
    // How far beyond a start plane a triangle must reach to be listed, relative to the plane's
    // offset: a few float roundings of a mapped corner (8 units in the last place).
    static constexpr double kStartPlaneTolerance = 1e-6;

    // Every triangle of every geometry of the rays' Embree scene (all of which rays of light see),
    // when there are at most kMaxTriangles of them; otherwise none, and serves() is false.
    explicit PrimaryVisibility(const RayScene& rays);
    bool serves() const { return !geometry_.empty(); }

    // How the frame's primary rays leave the eye: a ray through image point (x, y) (pixels) has
    // a direction proportional to to_world * camera_ray_direction(x, y), warped by warp (the
    // identity, or the warp of the region the eye is in).
    struct Eye {
        glm::vec3 origin;
        glm::mat3 to_world;
        glm::mat3 warp;
        int width, height;
        float tan_half_fov;
    };
    // A frame's triangles, seen from its eye; reused from frame to frame.
    class View {
    public:
        // Whether intersect can answer for this frame: not when the eye's warp flattens space.
        bool serves() const { return serves_; }

    private:
        friend class PrimaryVisibility;
        bool serves_ = false;
        // A triangle seen, as the rays' loop reads it (one cache line): its edge normals (oriented
        // so that the inside of every edge is >= 0) and their slack (kEdgeTolerance times each
        // normal's length), |det|, 1 / |n0 + n1 + n2|, negative where the eye is behind it (the
        // sum of a ray's weights times that is the cosine of its angle with the triangle's
        // normal), the least distance at which a ray can meet it, and its index among the scene's.
        struct alignas(64) Seen {
            float n0x, n0y, n0z, n1x, n1y, n1z, n2x, n2y, n2z;
            float slack0, slack1, slack2, det, per_normal, nearest;
            std::int32_t triangle;
        };
        std::vector<Seen> seen_;  // nearest first
        std::vector<std::int32_t> first_column_, last_column_;  // its image's columns of packets
        // The triangles seen in each strip of packets (rows by / kPacketSide): strip_start_[s] ..
        // strip_start_[s + 1] in strip_triangles_.
        std::vector<std::int32_t> strip_start_, strip_triangles_;
    };
    // Rays that start where they cross a plane, normal . x = offset, into the side normal points
    // to (beyond a warped region's face, or a portal's exit): only triangles reaching beyond it
    // are listed. Of the convex solids, they start outside those of which all of area (the
    // corners of the polygon they start in) lies strictly outside; without an area, outside all
    // but inside_geometry (the region they enter, or -1).
    struct Start {
        glm::dvec3 normal;
        double offset;
        int inside_geometry;
        std::span<const glm::dvec3> area;
    };
    void prepare(const Eye& eye, View& view, const Start* start = nullptr) const;
    // Whether any triangle of the geometry is listed in the view.
    bool shows(const View& view, unsigned geometry) const;
    // Lines from eye along (I + from_factor a a^T) d that cross the plane a . x = offset go on
    // along (I + to_factor a a^T) d from the eye returned, at the same t (a warped region's law
    // across a face square to its axis a, unit): they all pass through one point again.
    static glm::dvec3 eye_beyond(const glm::dvec3& eye, double from_factor, double to_factor, const glm::dvec3& axis,
                                 double offset);

    // The nearest hits of the packet whose top left pixel is (bx, by), lanes valid (-1), along
    // the directions (dx, dy, dz) the frame's eye gave them, as intersect_packet would return
    // them, beyond t_min[k] where given (rays that start there). False, with hits untouched,
    // when the packet overlaps more than kMaxCandidates triangles.
    bool intersect(const View& view, int bx, int by, const int* valid, const float* dx, const float* dy, const float* dz,
                   PacketHits& hits, const float* t_min = nullptr) const;

private:
    struct Projected;
    // The triangles the eye sees in front of it (beyond start, if given), and which convex solids
    // it is outside of, per geometry.
    void project_triangles(const Eye& eye, const Start* start, std::vector<Projected>& seen, std::vector<char>& outside) const;
    // Which convex solids rays that start beyond start's plane start outside of.
    void outside_at_start(const Start& start, std::vector<char>& outside) const;
    // The view's lists of the triangles seen (nearest first) and of those in each strip of packets.
    void list(const std::vector<Projected>& seen, int strips, View& view) const;
    // The view's triangles whose image overlaps the packet at (bx, by), nearest first, into
    // candidates: how many, or -1 for more than kMaxCandidates.
    int overlapping(const View& view, int bx, int by, std::int32_t* candidates) const;

    // Per scene triangle: its corners, its Embree geometry and primitive, and its mesh's
    // convex_winding.
    std::vector<glm::vec3> corners_;
    std::vector<unsigned> geometry_, primitive_;
    std::vector<int> convex_winding_;
};

}  // namespace bolyai
