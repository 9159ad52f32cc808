// Renders images of a loaded scene: Embree for visibility, Lambert or Phong shading with hard
// shadows, trilinear textures, a cube-map sky, linear shading written as sRGB.
//
// A frame is traced in strips of packets of 4x4 rays (render/packet.h), each packet stage by stage
// (trace_packet): generate the camera's rays; find what they meet (in scenes of few triangles
// without Embree: render/primary_visibility.h); follow the light paths of the lanes that meet
// portals, warped regions or avatars (render/packet_paths.h); queue what each lane met for
// shading; shade the points and look up the sky, sixteen lanes at once; add the colours to the
// film. The kernel is compiled in variants without texture, specular or element work
// (KernelFeatures), and each scene is rendered by the leanest variant that still draws it
// exactly (the same image as the general one, tests/unit/render_test.cpp).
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
#include "render/shading_inputs.h"
#include "render/sky.h"
#include "render/texture.h"
#include "scene/scene.h"
#include "space/ray_packet.h"
#include "space/ray_path.h"
#include "space/ray_scene.h"

namespace bolyai {

// The packet's stages pass these (render/packet.h, render/packet_paths.h).
struct CameraRays;
struct AvatarsMet;
struct ShadingQueue;
struct SkyRays;
struct PacketColours;
class PacketPaths;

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
    // How closely light follows its curve in rotating regions (space/ray_path.h, ChordBound): a
    // chord strays from it by at most this many pixels, and turns by at most this many degrees.
    double chord_pixels = 1.0 / 3;
    double chord_turn_deg = 20;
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
    // The scene must outlive the renderer, which builds its own Embree scene of it; or shares
    // rays, the scene's, which must outlive it too.
    explicit Renderer(const Scene& scene);
    Renderer(const Scene& scene, const RayScene& rays);
    ~Renderer();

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
    Renderer(const Scene& scene, std::unique_ptr<RayScene> own_rays, const RayScene* shared_rays);

    // What every packet of one image shares.
    struct Frame {
        int width, height;
        float tan_half_fov, footprint;
        glm::mat3 to_world;
        glm::vec3 origin;
        int eye_region;  // the warped region the eye is in, or -1
        // The up axis of the viewer's frame without pitch, the rotating regions the eye is in,
        // and how closely paths follow their curves there.
        glm::vec3 up;
        TurningRegions turning;
        ChordBound chords;
        int max_portal_depth;
        Shading shading;
        bool cached_shadows;
        std::span<const Avatar> avatars;
        // The primary rays' hits without Embree, and their paths' beyond warped regions' square
        // faces and portals, where the scene is small enough (null: Embree's).
        const EyeViews* views = nullptr;
    };
    Frame frame_of(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars) const;
    KernelFeatures kernel_features(const Frame& frame, const RenderSettings& settings) const;
    // The frame's views, kept per thread from frame to frame; null where they cannot serve it.
    const EyeViews* prepare_views(const Frame& frame) const;
    // accumulate, and with resolved (an image of traced_size(settings)) each strip of packets
    // written to it as sRGB as soon as it is traced.
    bool accumulate_strips(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars,
                           int first_sample, int samples, std::vector<glm::vec3>& sums, const std::atomic<bool>* abandon,
                           Image8* resolved) const;

    // One packet of 4x4 rays, whose top left pixel is (bx, by), stage by stage (render/packet_kernel.cpp).
    template <KernelFeatures kFeatures>
    void trace_packet(const Frame& frame, int bx, int by, int sample, std::vector<glm::vec3>& sums) const;
    using PacketKernel = void (Renderer::*)(const Frame&, int, int, int, std::vector<glm::vec3>&) const;
    static PacketKernel kernel_for(const KernelFeatures& features);
    // 1. The camera's rays through the packet's pixels; warped: from an eye inside a warped region.
    void generate_camera_rays(const Frame& frame, int bx, int by, int sample, bool warped, CameraRays& rays) const;
    // 2. Their nearest hits, and those of the segments of their paths.
    class PacketVisibility;
    // 3. Where nothing bends light, the hits are where the rays end.
    template <bool kTextures>
    void queue_hits(const Frame& frame, const CameraRays& rays, const PacketHits& hits, ShadingQueue& queue) const;
    // 3. Elsewhere, lanes that meet a portal, a warped region's boundary or an avatar follow their
    // light paths (the others are queued at once) and are queued where the paths end.
    template <bool kTextures>
    void follow_light_paths(const Frame& frame, const CameraRays& rays, PacketVisibility& visibility, PacketHits& hits,
                            ShadingQueue& queue) const;
    // Queues the lanes whose primary ray ends at its hit, and returns those whose path goes on.
    template <bool kTextures>
    LaneMask queue_primary_hits(const Frame& frame, const CameraRays& rays, const PacketHits& hits, AvatarsMet& met,
                                ShadingQueue& queue) const;
    template <bool kTextures>
    void queue_path_ends(const Frame& frame, const PacketPaths& paths, ShadingQueue& queue) const;
    // What is done where a path ends: on a solid or an avatar, a point to shade; in the sky, a
    // direction to look up; out of crossings, the scene's colour for that.
    template <bool kTextures>
    void queue_end(const Frame& frame, int lane, const PathEnd& end, ShadingQueue& queue) const;
    // 4. The queued points shaded, 5. the sky looked up: every lane's colour.
    template <KernelFeatures kFeatures>
    void shade(ShadingQueue& queue, Shading shading) const;
    void look_up_sky(SkyRays& sky, PacketColours& colours) const;
    // One path's end, shaded as a packet of one lane.
    glm::vec3 shade_end(const PathEnd& end, float footprint, Shading shading, std::span<const Avatar> avatars,
                        bool cached_shadows = true) const;

    const Scene& scene_;
    std::unique_ptr<RayScene> own_rays_;  // null where the rays are shared
    const RayScene& rays_;
    LightVisibilityCache light_cache_;
    SkyMap sky_;
    LightPathPacket::Tables path_tables_;
    PrimaryVisibility primary_visibility_;
    ViewFaces view_faces_;
    TextureSet textures_;
    ShadingInputs inputs_;
    PointShader shader_;
    // By geometry id (one entry at least): all ones where a light path goes on beyond what it
    // meets (a portal, a region's boundary), 0 on a solid.
    std::vector<int> paths_go_on_;
    KernelFeatures features_;
};

}  // namespace bolyai
