#include "render/renderer.h"

#include <algorithm>
#include <cmath>

#include <stb_image_resize.h>

#include "image/colour.h"
#include "render/packet.h"
#include "space/coincident.h"
#include "util/thread_pool.h"

namespace bolyai {
namespace {

// The average of n pixels' sums of samples each, as sRGB bytes: the table's indices in a loop
// that vectorises, then the lookups.
void write_srgb(const glm::vec3* sums, int n, int samples, std::uint8_t* out) {
    const float scale = 1.0f / float(std::max(1, samples));
    const float* linear = &sums[0].x;
    const std::uint8_t* table = linear_to_srgb8_table().data();
    constexpr int kBatch = 48;  // values per vector loop: a few registers' worth, on the stack
    alignas(64) int index[kBatch];
    for (int first = 0; first < 3 * n; first += kBatch) {
        const int count = std::min(kBatch, 3 * n - first);
        #pragma omp simd
        for (int c = 0; c < count; ++c) index[c] = linear_to_srgb8_index(linear[first + c] * scale);
        for (int c = 0; c < count; ++c) out[first + c] = table[index[c]];
    }
}

TextureSet textures_of(const Scene& scene) {
    TextureSet textures;
    for (const auto& texture : scene.textures) textures.add(texture.image);
    return textures;
}

}  // namespace

Renderer::Renderer(const Scene& scene) : Renderer(scene, std::make_unique<RayScene>(scene), nullptr) {}

Renderer::Renderer(const Scene& scene, const RayScene& rays) : Renderer(scene, nullptr, &rays) {}

Renderer::~Renderer() = default;

Renderer::Renderer(const Scene& scene, std::unique_ptr<RayScene> own_rays, const RayScene* shared_rays)
    : scene_(scene),
      own_rays_(std::move(own_rays)),
      rays_(own_rays_ ? *own_rays_ : *shared_rays),
      light_cache_(scene, rays_),
      sky_(scene.sky),
      path_tables_(scene, rays_),
      primary_visibility_(rays_),
      view_faces_(scene, rays_),
      textures_(textures_of(scene)),
      inputs_(scene, rays_, textures_, light_cache_),
      shader_(scene, rays_.handle()) {
    paths_go_on_.assign(std::max(rays_.geometry_count(), 1u), 0);
    for (unsigned geometry = 0; geometry < rays_.geometry_count(); ++geometry)
        if (rays_.surface(geometry).kind != SurfaceKind::Object) paths_go_on_[geometry] = -1;
    features_.textures = inputs_.textured();
    features_.specular = inputs_.specular();
    features_.elements = !scene.portals.empty() || std::any_of(scene.regions.begin(), scene.regions.end(), [](const Region& region) {
        return region.warps_light() || region.turns_light();
    });
}

glm::vec3 Renderer::trace(const glm::vec3& origin, const glm::vec3& direction, float footprint, Shading shading,
                          int warped_region, int max_portal_depth, std::span<const Avatar> avatars) const {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    int depth = max_portal_depth < 0 ? scene_.max_portal_depth : max_portal_depth;
    PathEnd end = trace_light_path(scene_, rays_, {origin, direction, warped_region, 1.0f}, depth, context, avatars);
    return shade_end(end, footprint, shading, avatars);
}

bool Renderer::render_into(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars,
                           int first_sample, int samples, std::vector<glm::vec3>& sums, Image8& image,
                           const std::atomic<bool>* abandon) const {
    if (traced_size(settings) != glm::ivec2(settings.width, settings.height)) {
        if (!accumulate(camera, settings, avatars, first_sample, samples, sums, abandon)) return false;
        resolve_into(sums, first_sample + samples, settings, image);
        return true;
    }
    // Traced at full size, each strip is written as sRGB as soon as its sums are complete, while
    // they are still in the core's cache, rather than read back from memory in a pass of its own.
    image.width = settings.width, image.height = settings.height, image.channels = 3;
    image.pixels.resize(std::size_t(settings.width) * settings.height * 3);
    return accumulate_strips(camera, settings, avatars, first_sample, samples, sums, abandon, &image);
}

bool Renderer::accumulate(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars,
                          int first_sample, int samples, std::vector<glm::vec3>& sums,
                          const std::atomic<bool>* abandon) const {
    return accumulate_strips(camera, settings, avatars, first_sample, samples, sums, abandon, nullptr);
}

Renderer::Frame Renderer::frame_of(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars) const {
    const glm::ivec2 size = traced_size(settings);
    Frame frame;
    frame.width = size.x;
    frame.height = size.y;
    frame.tan_half_fov = float(std::tan(glm::radians(camera.fov_deg) / 2));
    frame.footprint = 2 * frame.tan_half_fov / float(size.y);
    frame.to_world = glm::mat3_cast(glm::quat(camera.orientation));
    frame.origin = glm::vec3(camera.position);
    // A viewer whose eye is inside a warped region sends its primary rays already warped.
    frame.eye_region = warped_region_at(scene_, frame.origin);
    frame.up = glm::vec3(camera.up);
    if (rays_.turns_light())
        frame.turning = rotating_regions_beyond(scene_, camera.position, camera.orientation * glm::dvec3(0, 0, -1));
    frame.chords = {glm::radians(settings.chord_turn_deg), frame.footprint * settings.chord_pixels};
    frame.max_portal_depth = settings.max_portal_depth < 0 ? scene_.max_portal_depth : settings.max_portal_depth;
    frame.shading = settings.shading;
    frame.cached_shadows = settings.cached_shadows;
    frame.avatars = avatars;
    return frame;
}

Renderer::KernelFeatures Renderer::kernel_features(const Frame& frame, const RenderSettings& settings) const {
    if (!settings.specialised_kernel) return {true, true, true};
    KernelFeatures features = features_;
    // Avatars have a highlight of their own (add_avatar_hit) and are met only along light paths.
    features.specular = (features.specular || !frame.avatars.empty()) && settings.shading == Shading::Phong;
    features.elements = features.elements || !frame.avatars.empty() || frame.eye_region >= 0;
    return features;
}

const EyeViews* Renderer::prepare_views(const Frame& frame) const {
    thread_local EyeViews views;  // their arrays kept from frame to frame
    if (!primary_visibility_.serves()) return nullptr;
    glm::mat3 warp(1);
    if (frame.eye_region >= 0) {
        const Warp<float> eye_warp(scene_.regions[frame.eye_region].warped);
        for (int axis = 0; axis < 3; ++axis) warp[axis] = eye_warp(warp[axis]);
    }
    views.prepare(primary_visibility_, view_faces_, {frame.origin, frame.to_world, warp, frame.width, frame.height, frame.tan_half_fov},
                  frame.eye_region);
    return views.view(0) ? &views : nullptr;
}

bool Renderer::accumulate_strips(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars,
                                 int first_sample, int samples, std::vector<glm::vec3>& sums,
                                 const std::atomic<bool>* abandon, Image8* resolved) const {
    Frame frame = frame_of(camera, settings, avatars);
    const PacketKernel kernel = kernel_for(kernel_features(frame, settings));
    frame.views = prepare_views(frame);
    const int width = frame.width, height = frame.height;
    sums.resize(std::size_t(width) * height);
    // Sample s of a pixel filters textures over 1/(s+1) of its area: n samples spread evenly
    // cover the pixel in cells of about that size, so the average of many samples converges to
    // the box filter over the pixel instead of blurring the first sample's mip level once more.
    thread_local std::vector<Frame> frames_of_this_thread;  // the pool's threads reach it through sample_frames
    std::vector<Frame>& sample_frames = frames_of_this_thread;
    sample_frames.assign(std::size_t(std::max(0, samples)), frame);
    for (int k = 0; k < samples; ++k) sample_frames[k].footprint = frame.footprint / std::sqrt(float(first_sample + k + 1));
    // A task is a strip of packets across the image. Its rows of pixels are whole, so that
    // writing them as sRGB shares no cache line with the other thread's strips but at the ends
    // (where square tiles would share one with their neighbours on every row).
    const int strips = (height + kPacketSide - 1) / kPacketSide;
    ThreadPool::shared().parallel_for(std::size_t(strips), [&](std::size_t strip, unsigned) {
        if (abandon && abandon->load(std::memory_order_relaxed)) return;
        const int y0 = int(strip) * kPacketSide, y1 = std::min(y0 + kPacketSide, height);
        for (int bx = 0; bx < width; bx += kPacketSide)
            for (int k = 0; k < samples; ++k) (this->*kernel)(sample_frames[k], bx, y0, first_sample + k, sums);
        if (!resolved) return;
        for (int y = y0; y < y1; ++y) {
            const std::size_t row = std::size_t(y) * width;
            write_srgb(&sums[row], width, first_sample + samples, &resolved->pixels[row * 3]);
        }
    });
    return !(abandon && abandon->load());
}

glm::ivec2 traced_size(const RenderSettings& settings) {
    auto scaled = [&](int n) { return std::max(1, int(std::lround(n * settings.resolution_scale))); };
    return {scaled(settings.width), scaled(settings.height)};
}

Image8 resolve(const std::vector<glm::vec3>& sums, int samples, const RenderSettings& settings) {
    Image8 image;
    resolve_into(sums, samples, settings, image);
    return image;
}

void resolve_into(const std::vector<glm::vec3>& sums, int samples, const RenderSettings& settings, Image8& image) {
    const glm::ivec2 traced = traced_size(settings);
    thread_local std::vector<glm::vec3> upsampled;
    const std::vector<glm::vec3>* linear = &sums;
    if (traced != glm::ivec2(settings.width, settings.height)) {
        // Averaging commutes with this linear filter, so the sums are resized before dividing.
        // The triangle filter, magnifying, is bilinear interpolation between texel centres.
        upsampled.resize(std::size_t(settings.width) * settings.height);
        stbir_resize_float_generic(&sums[0].x, traced.x, traced.y, 0, &upsampled[0].x, settings.width, settings.height, 0, 3,
                                   STBIR_ALPHA_CHANNEL_NONE, 0, STBIR_EDGE_CLAMP, STBIR_FILTER_TRIANGLE,
                                   STBIR_COLORSPACE_LINEAR, nullptr);
        linear = &upsampled;
    }
    image.width = settings.width, image.height = settings.height, image.channels = 3;
    image.pixels.resize(std::size_t(settings.width) * settings.height * 3);
    const std::size_t width = std::size_t(settings.width);
    ThreadPool::shared().parallel_for(std::size_t(settings.height), [&](std::size_t row, unsigned) {
        write_srgb(&(*linear)[row * width], int(width), samples, &image.pixels[row * width * 3]);
    });
}

Image8 Renderer::render(const Camera& camera, const RenderSettings& settings, std::span<const Avatar> avatars) const {
    thread_local std::vector<glm::vec3> sums;  // kept, so that a frame allocates nothing but its image
    Image8 image;
    render_into(camera, settings, avatars, 0, std::max(1, settings.samples_per_pixel), sums, image);
    return image;
}

}  // namespace bolyai
