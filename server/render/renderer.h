// Renders images of a loaded scene: Embree for visibility, Lambert or Phong shading with hard
// shadows, trilinear textures, a cube-map sky, linear shading written as sRGB.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "image/image.h"
#include "render/camera.h"
#include "render/shading.h"
#include "space/ray_path.h"
#include "space/ray_scene.h"
#include "render/sky.h"
#include "render/texture.h"
#include "scene/scene.h"

namespace bolyai {

struct RenderSettings {
    int width = 800, height = 600;  // of the image delivered
    Shading shading = Shading::Phong;
    int samples_per_pixel = 1;  // 1: the pixel centre; more: stratified jitter
    int max_portal_depth = -1;  // portal crossings per ray; -1: the scene's own limit
    // Trace this fraction of width x height and upsample bilinearly: fewer rays, a softer image.
    double resolution_scale = 1;
};

// The size of the image the rays are traced for: width x height times resolution_scale, at least 1x1.
glm::ivec2 traced_size(const RenderSettings& settings);

// The average of accumulated sums (traced_size(settings) of them) as an sRGB image of the
// settings' width x height, upsampled in linear light if traced smaller.
Image8 resolve(const std::vector<glm::vec3>& sums, int samples, const RenderSettings& settings);

class Renderer {
public:
    // The scene must outlive the renderer.
    explicit Renderer(const Scene& scene);

    Image8 render(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars = {}) const;
    // Adds samples more samples per pixel (numbers first_sample on: sample 0 is the pixel
    // centre) to sums, linear RGB, one per traced pixel (resized if empty). For progressive refinement.
    void accumulate(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars,
                    int first_sample, int samples, std::vector<glm::vec3>& sums) const;
    // Linear radiance of the light arriving at origin from the unit direction, along its path
    // through portals and warped regions; footprint is the world size of a pixel at unit
    // distance (drives texture filtering); warped_region is the one containing origin, or -1.
    glm::vec3 trace(const glm::vec3& origin, const glm::vec3& direction, float footprint, Shading shading,
                    int warped_region = -1, int max_portal_depth = -1, std::span<const Avatar> avatars = {}) const;

    // The scene as the shading law reads it (render/shading.h), for renderers built on this one.
    ShadingScene shading() const { return {scene_, rays_, sky_, textures_, texel_density_}; }

private:
    using Hit = ShadingPoint;
    glm::vec3 combine(const Hit& hit, const glm::vec3& direction, float footprint, Shading shading,
                      const LightSample* samples, const bool* visible) const;

    // What every packet of one image shares.
    struct Frame {
        int width, height;
        float tan_half_fov, footprint;
        glm::mat3 to_world;
        glm::vec3 origin;
        int eye_region;
        const RenderSettings* settings;
        std::span<const Avatar> avatars;
    };
    static constexpr std::size_t kMaxPacketLights = 8;
    PathEnd light_path(const glm::vec3& origin, const glm::vec3& direction, int warped_region, int max_portal_depth,
                       std::span<const Avatar> avatars) const;
    glm::vec3 shade_end(const PathEnd& end, float footprint, Shading shading, std::span<const Avatar> avatars) const;
    glm::vec3 primary_direction(const Frame& frame, int x, int y, int sample) const;
    void trace_packet(const Frame& frame, int bx, int by, int sample, std::vector<glm::vec3>& sums) const;
    Hit surface_hit(const Surface& surface, unsigned primitive, float u, float v, const glm::vec3& direction,
                    float apparent_distance) const;

    const Scene& scene_;
    RayScene rays_;
    SkyMap sky_;
    std::vector<MipTexture> textures_;
    std::vector<std::vector<float>> texel_density_;  // per object, per triangle
};

}  // namespace bolyai
