#include "render/reference.h"

#include <cmath>
#include <mutex>
#include <random>

#include "space/coincident.h"
#include "space/ray_path.h"
#include "util/thread_pool.h"

namespace bolyai {
namespace {

// Sample s of n in the pixel: the centre when there is one sample; otherwise one uniformly jittered
// sample per cell of a k x k grid (k = floor(sqrt(n))), and any samples beyond k^2 anywhere. The
// generator is seeded per pixel: repeatable, and independent of the interactive renderer's R2
// sequence, so an interactive image's own sample pattern does not flatter its error.
class PixelSampler {
public:
    PixelSampler(int x, int y, int width, int samples)
        : samples_(samples), grid_(int(std::sqrt(double(samples)))),
          random_(std::uint32_t(y) * std::uint32_t(width) + std::uint32_t(x)) {}

    glm::dvec2 operator()(int s) {
        if (samples_ == 1) return {0.5, 0.5};
        glm::dvec2 jitter(unit_(random_), unit_(random_));
        if (s >= grid_ * grid_) return jitter;
        return (glm::dvec2(s % grid_, s / grid_) + jitter) / double(grid_);
    }

private:
    int samples_, grid_;
    std::mt19937 random_;
    std::uniform_real_distribution<double> unit_;
};

}  // namespace

Image8 ReferenceRenderer::render(const Camera& camera, const ReferenceSettings& settings) const {
    return settings.precision == Precision::Double ? render_in<double>(camera, settings)
                                                   : render_in<float>(camera, settings);
}

template <typename T>
Image8 ReferenceRenderer::render_in(const Camera& camera, const ReferenceSettings& settings) const {
    const int width = settings.width, height = settings.height, samples = std::max(1, settings.samples_per_pixel);
    const T tan_half_fov = T(std::tan(glm::radians(camera.fov_deg) / 2));
    const glm::mat<3, 3, T> to_world = glm::mat3_cast(glm::qua<T>(camera.orientation));
    const Vec3<T> origin(camera.position);
    const int eye_region = warped_region_at(renderer_.scene(), glm::vec3(origin));
    const TurningRegions turning = rotating_regions_beyond(renderer_.scene(), camera.position, camera.orientation * glm::dvec3(0, 0, -1));
    const ChordBound chords = ChordBound::for_view(settings.chord_pixels, settings.chord_turn_deg, camera.fov_deg, height);
    const Vec3<T> up(camera.up);
    // The renderer's footprint of a pixel, or none: the finest texture level.
    const float footprint = settings.exact_textures ? 0.0f : float(2 * tan_half_fov / T(height));

    std::vector<glm::vec3> sums(std::size_t(width) * height, glm::vec3(0));
    int rows_done = 0;
    std::mutex progress_mutex;
    ThreadPool::shared().parallel_for(std::size_t(height), [&](std::size_t row, unsigned) {
        const int y = int(row);
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        for (int x = 0; x < width; ++x) {
            PixelSampler sampler(x, y, width, samples);
            glm::vec3 sum(0);
            for (int s = 0; s < samples; ++s) {
                glm::dvec2 at = sampler(s);
                Vec3<T> direction = glm::normalize(
                    to_world * camera_ray_direction<T>(T(x + at.x), T(y + at.y), width, height, tan_half_fov));
                BasicPathEnd<T> end = trace_light_path<T>(renderer_.scene(), renderer_.rays(), {origin, direction, eye_region, T(1), up, turning, chords},
                                                          settings.max_portal_depth, context);
                sum += renderer_.shade_exactly(PathEnd(end), footprint, settings.shading);
            }
            sums[std::size_t(y) * width + x] = sum;
        }
        if (settings.progress) {
            std::lock_guard lock(progress_mutex);
            settings.progress(++rows_done, height);
        }
    });
    RenderSettings output;
    output.width = width;
    output.height = height;
    return resolve(sums, samples, output);
}

}  // namespace bolyai
