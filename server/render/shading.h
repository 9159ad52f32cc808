// Shading (SPEC section 4): the light law, the points a packet shades, and Lambert or Phong with
// hard shadows over sixteen of them at once.
//
// The light law is written once, for one point (light_arrival: the light cache asks it of its
// corners); the lanes' form (light_arrivals) applies the same inline formula lane by lane in loops
// the compiler vectorises, and the tests hold the two to the same bits.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>

#include <embree3/rtcore.h>
#include <glm/glm.hpp>

#include "render/light_cache.h"
#include "scene/scene.h"
#include "util/lanes.h"

namespace bolyai {

enum class Shading { Lambert, Phong };

// What one light delivers to a surface point: the unit direction (tx, ty, tz) towards it, how far
// away it is (infinity for a distant light), and the falloff of its power (intensity * colour)
// there: 1 for a distant light, 1 / (4 pi r^2) for a point light r away. A surface facing it at
// N.L receives power * falloff * max(0, N.L).
struct LightArrival {
    float tx, ty, tz, distance, falloff;
};

inline LightArrival distant_light_arrival(const glm::vec3& light_direction) {
    return {-light_direction.x, -light_direction.y, -light_direction.z, std::numeric_limits<float>::infinity(), 1};
}

inline LightArrival point_light_arrival(const glm::vec3& light_position, float px, float py, float pz) {
    const float ox = light_position.x - px, oy = light_position.y - py, oz = light_position.z - pz;
    const float squared = ox * ox + oy * oy + oz * oz, length = std::sqrt(squared);
    return {ox / length, oy / length, oz / length, length, 1 / (4 * std::numbers::pi_v<float> * squared)};
}

// The light law at one point.
inline LightArrival light_arrival(const Light& light, const glm::vec3& position) {
    return light.kind == Light::Kind::Distant ? distant_light_arrival(light.direction)
                                              : point_light_arrival(light.position, position.x, position.y, position.z);
}

// N.L: at most 0 where the light is behind the surface.
inline float light_cosine(const LightArrival& arrival, float nx, float ny, float nz) {
    return nx * arrival.tx + ny * arrival.ty + nz * arrival.tz;
}

// The light law at sixteen points at once, lane k at (px, py, pz)[k] with unit normal (nx, ny, nz)[k].
struct LightArrivals {
    alignas(64) float tx[kLanes], ty[kLanes], tz[kLanes];
    alignas(64) float distance[kLanes], falloff[kLanes], cosine[kLanes];
};
void light_arrivals(const Light& light, const float* px, const float* py, const float* pz, const float* nx, const float* ny,
                    const float* nz, LightArrivals& out);

// Up to sixteen surface points waiting to be shaded, one array per quantity. The loops over them
// run over all sixteen lanes, so that each compiles to a few vector instructions: lanes past
// count are zeroed before shading (a zero normal faces no light), and what they compute is never
// used. Left uninitialised until then: most packets fill every lane, and clearing 1.3 kB for
// each of them cost more than shading some.
struct ShadingPoints {
    int count = 0;
    int lane[kLanes];  // the packet lane each point came from
    alignas(64) float px[kLanes], py[kLanes], pz[kLanes];  // position, from the triangle's own coordinates
    alignas(64) float nx[kLanes], ny[kLanes], nz[kLanes];  // unit normal on the side the viewer sees
    alignas(64) float vx[kLanes], vy[kLanes], vz[kLanes];  // unit direction back towards the viewer
    alignas(64) float albedo_r[kLanes], albedo_g[kLanes], albedo_b[kLanes];
    // Textured points: where to look, and the pixel's footprint in texels of level 0. The
    // texture (-1: untextured) replaces the albedo in ShadingInputs::sample_textures.
    alignas(64) int texture[kLanes];
    alignas(64) float texture_u[kLanes], texture_v[kLanes], footprint_texels[kLanes];
    alignas(64) float ka[kLanes], kd[kLanes], ks[kLanes], ns[kLanes];
    // Where each point's word on its shadows is in the light cache (no cell: not cached), read
    // into visible and uncertain once all the packet's points are added (read_cached_shadows),
    // unless they are known already (points on a triangle the cache says the same of throughout).
    LightVisibilityCache::Cell cache_cell[kLanes];
    bool shadows_known = false;
    // Lights below LightVisibilityCache::kMaxLights, one bit each: seen for certain, or to be
    // traced. Lights beyond are always traced.
    alignas(64) std::uint8_t visible[kLanes], uncertain[kLanes];

    void read_cached_shadows() {
        if (shadows_known) return;
        for (int k = 0; k < count; ++k) {
            const LightVisibilityCache::Visibility cached = LightVisibilityCache::read(cache_cell[k]);
            visible[k] = cached.visible, uncertain[k] = cached.uncertain;
        }
    }

    void zero_unused_lanes() {
        for (int k = count; k < kLanes; ++k) {
            px[k] = py[k] = pz[k] = nx[k] = ny[k] = nz[k] = vx[k] = vy[k] = vz[k] = 0;
            albedo_r[k] = albedo_g[k] = albedo_b[k] = footprint_texels[k] = ka[k] = kd[k] = ks[k] = ns[k] = 0;
            visible[k] = uncertain[k] = 0;
            texture[k] = -1;
        }
    }
};

// Lambert, sum over lights of visible * albedo * E * max(0, N.L), or Phong, kd * that + ks * sum of
// visible * E * max(0, R.V)^ns + ka * albedo * ambient, with hard shadows: from the light cache
// where it is certain, by shadow rays (which see solids only) where it is not.
class PointShader {
public:
    // The scene must outlive the shader; occluders is its Embree scene.
    PointShader(const Scene& scene, RTCScene occluders) : scene_(scene), occluders_(occluders) {}

    // Point k's linear colour into (red[k], green[k], blue[k]); kSpecular false leaves the
    // highlights out (the scene has none).
    template <bool kSpecular>
    void shade(ShadingPoints& points, Shading shading, float* red, float* green, float* blue) const;

private:
    struct Sums;
    // Which points light l lights: -1 where it faces them and nothing stands between.
    void lit_points(std::size_t l, const ShadingPoints& points, const LightArrivals& arrivals, RTCRay16& shadows,
                    int* lit) const;

    const Scene& scene_;
    RTCScene occluders_;
};

}  // namespace bolyai
