// A loaded scene: triangle meshes with materials, lights, sky, the start pose and the
// non-Euclidean elements, all in world space and already validated. Nothing here knows
// about Embree or rendering; scene/load.h builds it from a scene file.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "image/image.h"

namespace bolyai {

// Triangles with per-vertex texture coordinates and shading normals. Counter-clockwise faces;
// the geometric normal is normalize(cross(v1 - v0, v2 - v0)).
struct TriangleMesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec2> uvs;              // empty, or one per position
    // Empty (shaded flat, by the geometric normal), or one unit normal per position, interpolated
    // across each triangle for shading (a smooth surface made of flat triangles).
    std::vector<glm::vec3> normals;
    std::vector<glm::uvec3> triangles;
    std::vector<int> source_lines;           // per triangle: OBJ line it came from (0: generated)
};

// A texture as loaded: sRGB-encoded pixels; render/texture.h turns it into mip levels.
struct TextureImage {
    std::string name;
    Image8 image;
};

struct Material {
    std::string name;
    glm::vec3 albedo{0.8f};
    int texture = -1;  // index into Scene::textures, or -1
    float ka = 1, kd = 1, ks = 0, ns = 16;
};

struct SceneObject {
    std::string name;
    TriangleMesh mesh;
    int material = 0;
};

struct Light {
    enum class Kind { Distant, Point } kind = Kind::Distant;
    glm::vec3 direction{0, -1, 0};  // distant: unit, the way the light travels
    glm::vec3 position{0};          // point
    float intensity = 1;
    glm::vec3 colour{1};
};

// A similarity transform x -> k R x + t: the map a portal applies to a crossing state.
struct Similarity {
    glm::dquat rotation{1, 0, 0, 0};
    double scale = 1;
    glm::dvec3 translation{0};

    glm::dvec3 apply_point(const glm::dvec3& p) const { return scale * (rotation * p) + translation; }
    glm::dvec3 apply_vector(const glm::dvec3& v) const { return scale * (rotation * v); }
    Similarity inverse() const {
        glm::dquat r = glm::conjugate(rotation);
        return {r, 1 / scale, -(1 / scale) * (r * translation)};
    }
};

struct Portal {
    std::string name;
    TriangleMesh mesh;
    Similarity transform;
    int twin = -1;  // index of the portal whose surface is this one's image, or -1 (one-way)
};

struct WarpedRegion {
    glm::dvec3 axis;      // unit
    double intensity;
    bool compressed;      // sigma = +1 compressed, -1 stretched
    // W = I + sigma*i*a*a^T
    glm::dmat3 direction_map() const {
        double sigma = compressed ? 1 : -1;
        return glm::dmat3(1.0) + sigma * intensity * glm::outerProduct(axis, axis);
    }
};

struct ScalingRegion {
    glm::dvec3 axis;
    double final_size, length, ceiling;
};

struct RotatingRegion {
    glm::dvec3 axis;
    double angle_deg;
    glm::dvec3 body_axis;  // unit, in the body's frame
    double length;
};

struct Region {
    enum class Kind { Warped, Scaling, Rotating } kind;
    std::string name;
    TriangleMesh mesh;  // closed
    WarpedRegion warped{};
    ScalingRegion scaling{};
    RotatingRegion rotating{};

    bool warps_light() const { return kind == Kind::Warped; }
    bool turns_light() const { return kind == Kind::Rotating; }  // and bodies (SPEC 3.4)
};

enum class SkyKind { Colour, CubeCross };

struct Sky {
    SkyKind kind = SkyKind::Colour;
    glm::vec3 colour{0};
    Image8 cube_cross;  // 4x3 cross layout, for CubeCross
};

struct StartPose {
    glm::dvec3 position{0};
    double yaw_deg = 0, pitch_deg = 0;
};

struct Scene {
    std::string name, description;
    std::string source_path;
    // What loading let pass but a user may want to know (triangles dropped, materials not found),
    // one line each, naming the file.
    std::vector<std::string> warnings;
    // Where the scene's coordinates start, in the file's (world) coordinates: every position in
    // the scene (meshes, lights, start, floor, ceilings, portal translations) is relative to it,
    // so that float geometry and rays keep their precision in a scene far from the file's origin.
    // World = scene position + anchor. Zero for scenes that start near the origin.
    glm::dvec3 anchor{0};
    double floor_y = -200, eye_height = 200, body_radius = 20, walk_speed = 200;
    double fov_deg = 90;
    StartPose start;
    glm::vec3 ambient{0.05f};
    int max_portal_depth = 16;
    glm::vec3 exhausted_colour{0};
    Sky sky;
    std::vector<TextureImage> textures;
    std::vector<Material> materials;
    std::vector<SceneObject> objects;
    std::vector<Light> lights;
    std::vector<Portal> portals;
    std::vector<Region> regions;
};

}  // namespace bolyai
