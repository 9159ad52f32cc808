#include "render/shading.h"

#include "render/lane_math.h"
#include "space/ray_offset.h"
#include "space/ray_packet.h"
#include "util/lane_select.h"

namespace bolyai {

void light_arrivals(const Light& light, const float* __restrict px, const float* __restrict py, const float* __restrict pz,
                    const float* __restrict nx, const float* __restrict ny, const float* __restrict nz,
                    LightArrivals& __restrict out) {
    if (light.kind == Light::Kind::Distant) {
        const glm::vec3 direction = light.direction;
        #pragma omp simd
        for (int k = 0; k < kLanes; ++k) {
            const LightArrival arrival = distant_light_arrival(direction);
            out.tx[k] = arrival.tx, out.ty[k] = arrival.ty, out.tz[k] = arrival.tz;
            out.distance[k] = arrival.distance, out.falloff[k] = arrival.falloff;
            out.cosine[k] = light_cosine(arrival, nx[k], ny[k], nz[k]);
        }
    } else {
        const glm::vec3 position = light.position;
        #pragma omp simd
        for (int k = 0; k < kLanes; ++k) {
            const LightArrival arrival = point_light_arrival(position, px[k], py[k], pz[k]);
            out.tx[k] = arrival.tx, out.ty[k] = arrival.ty, out.tz[k] = arrival.tz;
            out.distance[k] = arrival.distance, out.falloff[k] = arrival.falloff;
            out.cosine[k] = light_cosine(arrival, nx[k], ny[k], nz[k]);
        }
    }
}

// What the lights deliver to each point, summed light by light.
struct PointShader::Sums {
    alignas(64) float diffuse_r[kLanes] = {}, diffuse_g[kLanes] = {}, diffuse_b[kLanes] = {};
    alignas(64) float specular_r[kLanes] = {}, specular_g[kLanes] = {}, specular_b[kLanes] = {};
};

namespace {

void add_diffuse(const glm::vec3& power, const LightArrivals& arrivals, const int* lit, float* __restrict red,
                 float* __restrict green, float* __restrict blue) {
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k) {
        float weight = lit[k] ? arrivals.cosine[k] * arrivals.falloff[k] : 0.0f;
        red[k] += weight * power.x, green[k] += weight * power.y, blue[k] += weight * power.z;
    }
}

// The highlight's max(0, R.V)^ns for the mirror direction R = 2 (N.L) N - L of the light about
// the normal; the power only where the point is lit, has a highlight at all and R.V > 0.
void add_highlight(const glm::vec3& power, const ShadingPoints& points, const LightArrivals& arrivals, const float* n_dot_v,
                   const int* lit, float* __restrict red, float* __restrict green, float* __restrict blue) {
    alignas(64) float r_dot_v[kLanes];
    alignas(64) int highlighted[kLanes];
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k) {
        float t_dot_v = arrivals.tx[k] * points.vx[k] + arrivals.ty[k] * points.vy[k] + arrivals.tz[k] * points.vz[k];
        r_dot_v[k] = 2 * arrivals.cosine[k] * n_dot_v[k] - t_dot_v;
        highlighted[k] = (lit[k] != 0) & (points.ks[k] > 0) & (r_dot_v[k] > 0) ? -1 : 0;
    }
    int any_highlighted = 0;
    #pragma omp simd reduction(| : any_highlighted)
    for (int k = 0; k < kLanes; ++k) any_highlighted |= highlighted[k];
    if (!any_highlighted) return;
    alignas(64) float lobe[kLanes];
    highlight_lobes(r_dot_v, points.ns, lobe);
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k) {
        float highlight = highlighted[k] ? lobe[k] * arrivals.falloff[k] : 0.0f;
        red[k] += highlight * power.x, green[k] += highlight * power.y, blue[k] += highlight * power.z;
    }
}

}  // namespace

void PointShader::lit_points(std::size_t l, const ShadingPoints& points, const LightArrivals& arrivals, RTCRay16& shadows,
                             int* lit) const {
    // Lit for certain where the cache says so; shadow rays, sixteen at a time, where it is not
    // sure. Lanes past the points' count face no light (their normals are zero). Conditions as
    // ints: GCC vectorises no select on a combination of bools.
    const unsigned cached_bit = l < LightVisibilityCache::kMaxLights ? 1u << l : 0u;
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k) lit[k] = -(int(arrivals.cosine[k] > 0) & int((points.visible[k] & cached_bit) != 0));
    alignas(64) int traced[kLanes];
    const int uncached = int(cached_bit == 0);
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k)
        traced[k] = -(int(arrivals.cosine[k] > 0) & (int((points.uncertain[k] & cached_bit) != 0) | uncached));
    const std::uint32_t tracing = lane_bits<kLanes>(traced);
    if (!tracing) return;
    empty_packet_rays(shadows);
    for_each_lane(tracing, [&](int k) {
        // Portal and region surfaces cast no shadows.
        glm::vec3 from = offset_ray_origin({points.px[k], points.py[k], points.pz[k]}, {points.nx[k], points.ny[k], points.nz[k]});
        set_packet_ray(shadows, k, from, {arrivals.tx[k], arrivals.ty[k], arrivals.tz[k]}, arrivals.distance[k], kSolidMask);
    });
    RTCIntersectContext incoherent;
    rtcInitIntersectContext(&incoherent);
    occluded_packet(traced, occluders_, incoherent, shadows);
    for_each_lane(tracing, [&](int k) { lit[k] = shadows.tfar[k] >= 0 ? -1 : 0; });  // -inf when occluded
}

template <bool kSpecular>
void PointShader::shade(ShadingPoints& points, Shading shading, float* __restrict red, float* __restrict green,
                        float* __restrict blue) const {
    // Read now, the last moment, for the lines located while the points were added to arrive.
    points.read_cached_shadows();
    const bool phong = shading == Shading::Phong;
    Sums sums;
    alignas(64) float n_dot_v[kLanes];
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k)
        n_dot_v[k] = points.nx[k] * points.vx[k] + points.ny[k] * points.vy[k] + points.nz[k] * points.vz[k];
    RTCRay16 shadows{};  // zeroed once: Embree's AVX2 kernels check lanes the valid mask leaves out too
    for (std::size_t l = 0; l < scene_.lights.size(); ++l) {
        const Light& light = scene_.lights[l];
        LightArrivals arrivals;
        light_arrivals(light, points.px, points.py, points.pz, points.nx, points.ny, points.nz, arrivals);
        alignas(64) int lit[kLanes];
        lit_points(l, points, arrivals, shadows, lit);
        const glm::vec3 power = light.intensity * light.colour;
        add_diffuse(power, arrivals, lit, sums.diffuse_r, sums.diffuse_g, sums.diffuse_b);
        if constexpr (kSpecular)
            if (phong) add_highlight(power, points, arrivals, n_dot_v, lit, sums.specular_r, sums.specular_g, sums.specular_b);
    }
    const glm::vec3 ambient = scene_.ambient;
    if (!phong) {
        #pragma omp simd
        for (int k = 0; k < kLanes; ++k)
            red[k] = points.albedo_r[k] * sums.diffuse_r[k], green[k] = points.albedo_g[k] * sums.diffuse_g[k],
            blue[k] = points.albedo_b[k] * sums.diffuse_b[k];
        return;
    }
    #pragma omp simd
    for (int k = 0; k < kLanes; ++k) {
        red[k] = points.kd[k] * points.albedo_r[k] * sums.diffuse_r[k] + points.ka[k] * points.albedo_r[k] * ambient.x;
        green[k] = points.kd[k] * points.albedo_g[k] * sums.diffuse_g[k] + points.ka[k] * points.albedo_g[k] * ambient.y;
        blue[k] = points.kd[k] * points.albedo_b[k] * sums.diffuse_b[k] + points.ka[k] * points.albedo_b[k] * ambient.z;
        if constexpr (kSpecular)
            red[k] += points.ks[k] * sums.specular_r[k], green[k] += points.ks[k] * sums.specular_g[k],
                blue[k] += points.ks[k] * sums.specular_b[k];
    }
}

template void PointShader::shade<false>(ShadingPoints&, Shading, float*, float*, float*) const;
template void PointShader::shade<true>(ShadingPoints&, Shading, float*, float*, float*) const;

}  // namespace bolyai
