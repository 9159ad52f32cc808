// Renders images of a loaded scene: Embree for visibility, Lambert or Phong shading with hard
// shadows, trilinear textures, a cube-map sky, linear shading written as sRGB.
//
// Rays go sixteen at a time (4x4 pixels) through one fused kernel: generate, intersect (in scenes
// of few triangles, primary rays without Embree: render/primary_visibility.h), follow
// the lanes that meet portals or warped regions, shade in structure-of-arrays loops, write. The
// kernel is compiled in variants without texture, specular or element work, and each scene is
// rendered by the leanest variant that still draws it exactly (the same image as the general
// one, tests/unit/render_test.cpp).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "image/image.h"
#include "render/camera.h"
#include "render/eye_views.h"
#include "render/light_cache.h"
#include "render/primary_visibility.h"
#include "render/shading.h"
#include "render/sky.h"
#include "render/texture.h"
#include "scene/scene.h"
#include "space/ray_path.h"
#include "space/ray_scene.h"

namespace bolyai {

struct RenderSettings {
    int width = 800, height = 600;  // of the image delivered
    Shading shading = Shading::Phong;
    int samples_per_pixel = 1;  // 1: the pixel centre; more: stratified jitter
    int max_portal_depth = -1;  // portal crossings per ray; -1: the scene's own limit
    // Shadows of static geometry from the visibility cache where it is certain (render/light_cache.h);
    // false: a shadow ray for every lit point, as the reference does.
    bool cached_shadows = true;
    // The kernel variant fitted to the scene; false: the general one (for the benchmark's table).
    bool specialised_kernel = true;
    // Trace this fraction of width x height and upsample bilinearly: fewer rays, a softer image.
    double resolution_scale = 1;
};

// The size of the image the rays are traced for: width x height times resolution_scale, at least 1x1.
glm::ivec2 traced_size(const RenderSettings& settings);

// The average of accumulated sums (traced_size(settings) of them) as an sRGB image of the
// settings' width x height, upsampled in linear light if traced smaller.
Image8 resolve(const std::vector<glm::vec3>& sums, int samples, const RenderSettings& settings);
// The same into an image kept from frame to frame: its pixels are reused, not allocated again.
void resolve_into(const std::vector<glm::vec3>& sums, int samples, const RenderSettings& settings, Image8& image);

class Renderer {
public:
    // The scene must outlive the renderer.
    explicit Renderer(const Scene& scene);

    Image8 render(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars = {}) const;
    // Adds samples more samples per pixel (numbers first_sample on: sample 0 is the pixel
    // centre) to sums, linear RGB, one per traced pixel (resized to that). Sample 0 sets the sums
    // rather than adding to them, so they need no clearing. For progressive refinement.
    // Stops early, returning false, once *abandon is set (the sums are then of no use).
    bool accumulate(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars,
                    int first_sample, int samples, std::vector<glm::vec3>& sums,
                    const std::atomic<bool>* abandon = nullptr) const;
    // accumulate, then resolve_into the image: the average of all first_sample + samples samples.
    // Returns false, as accumulate, once abandoned (the image is then of no use).
    bool render_into(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars,
                     int first_sample, int samples, std::vector<glm::vec3>& sums, Image8& image,
                     const std::atomic<bool>* abandon = nullptr) const;
    // Linear radiance of the light arriving at origin from the unit direction, along its path
    // through portals and warped regions; footprint is the world size of a pixel at unit
    // distance (drives texture filtering); warped_region is the one containing origin, or -1.
    glm::vec3 trace(const glm::vec3& origin, const glm::vec3& direction, float footprint, Shading shading,
                    int warped_region = -1, int max_portal_depth = -1, std::span<const Avatar> avatars = {}) const;

    // What the scene needs of the kernel; a variant may leave out what is false.
    struct KernelFeatures {
        bool textures;  // some material has a texture
        bool specular;  // some material has a specular term
        bool elements;  // portals or regions that bend light (avatars count at render time)
    };
    KernelFeatures scene_features() const { return features_; }

    const Scene& scene() const { return scene_; }
    const RayScene& rays() const { return rays_; }
    // What the eye sees where a path ends, with a shadow ray for every lit point (no cache); a
    // footprint of 0 reads textures' finest level bilinearly. For the reference renderer.
    glm::vec3 shade_exactly(const PathEnd& end, float footprint, Shading shading) const {
        return shade_end(end, footprint, shading, {}, false);
    }

private:
    struct ShadingPoints;
    // What every packet of one image shares.
    struct Frame {
        int width, height;
        float tan_half_fov, footprint;
        glm::mat3 to_world;
        glm::vec3 origin;
        int eye_region;
        int max_portal_depth;
        Shading shading;
        bool cached_shadows;
        std::span<const Avatar> avatars;
        // The primary rays' hits without Embree, and their paths' beyond warped regions' square
        // faces, where the scene is small enough (null: Embree's).
        const EyeViews* views = nullptr;
    };
    // accumulate, and with resolved (an image of traced_size(settings)) each strip of packets
    // written to it as sRGB as soon as it is traced.
    bool accumulate_strips(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars,
                          int first_sample, int samples, std::vector<glm::vec3>& sums, const std::atomic<bool>* abandon,
                          Image8* resolved) const;
    template <bool kTextures, bool kSpecular, bool kElements>
    void trace_packet(const Frame& frame, int bx, int by, int sample, std::vector<glm::vec3>& sums) const;
    using PacketKernel = void (Renderer::*)(const Frame&, int, int, int, std::vector<glm::vec3>&) const;
    PacketKernel kernel_for(const KernelFeatures& features) const;

    struct SkyRays;
    // Adds a solid's hit to the points to shade, with the cache's word on its shadows.
    template <bool kTextures>
    void add_solid_hit(ShadingPoints& points, int lane, unsigned geometry, unsigned primitive, float u, float v,
                       const glm::vec3& direction, float apparent_distance, float footprint, bool cached_shadows) const;
    // add_solid_hit for all sixteen lanes of a packet (as the first points) when they met one
    // triangle, as most packets do: its data read once, the points filled in vector loops.
    template <bool kTextures>
    void add_triangle_hits(ShadingPoints& points, unsigned geometry, unsigned primitive, const float* u, const float* v,
                           const float* dx, const float* dy, const float* dz, const float* apparent_distance,
                           float footprint, bool cached_shadows) const;
    // Replaces the albedo of textured points by their textures' colours.
    void sample_textures(ShadingPoints& points) const;
    // A light path's end on the avatar at position, travelling along the unit direction.
    void add_avatar_hit(ShadingPoints& points, int lane, const glm::vec3& position, const glm::vec3& direction,
                        const Avatar& avatar) const;
    // Lambert or Phong with hard shadows for up to sixteen points at once, in linear RGB: point k's
    // colour is (red[k], green[k], blue[k]).
    template <bool kSpecular>
    void shade_points(ShadingPoints& points, Shading shading, float* red, float* green, float* blue) const;
    glm::vec3 shade_end(const PathEnd& end, float footprint, Shading shading, std::span<const Avatar> avatars,
                        bool cached_shadows = true) const;

    const Scene& scene_;
    RayScene rays_;
    LightVisibilityCache light_cache_;
    SkyMap sky_;
    LightPathPacket::Tables path_tables_;
    PrimaryVisibility primary_visibility_;
    ViewFaces view_faces_;
    TextureSet textures_;
    // What shading needs of a solid, one lookup away from its Embree geometry id rather than a
    // chain of them through the scene: a hit costs a few hundred instructions, and this saves tens.
    struct SolidLook {
        const Material* material = nullptr;  // null: not a solid (a portal or a region)
        const glm::vec3* positions = nullptr;
        const glm::uvec3* triangles = nullptr;
        const glm::vec3* normals = nullptr;  // per triangle
        const glm::vec3* vertex_normals = nullptr;  // per vertex, for shading; null: shaded flat
        int texture = -1;                      // in textures_; -1: untextured
        const glm::vec2* uvs = nullptr;       // with a texture
        std::vector<float> texel_density;     // with a texture: texels per unit of length, per triangle
    };
    std::vector<SolidLook> solids_;  // by geometry id
    // By geometry id (one entry at least): all ones where a light path goes on beyond what it
    // meets (a portal, a region's boundary), 0 on a solid.
    std::vector<int> paths_go_on_;
    KernelFeatures features_;
};

}  // namespace bolyai
