// What an image converges to, for judging every faster setting against: light paths with their
// state in double precision (each segment handed to Embree as a float ray), a deep crossing limit,
// many jittered samples per pixel and exact texture filtering. The transport is the light paths'
// own (space/ray_path.h) and the shading the renderer's (Renderer::shade_exactly); only the precision,
// the limits and the sampling differ. `bolyai render --reference` renders one.
#pragma once

#include <functional>

#include "image/image.h"
#include "render/camera.h"
#include "render/renderer.h"

namespace bolyai {

enum class Precision { Float, Double };

struct ReferenceSettings {
    int width = 400, height = 300;
    Shading shading = Shading::Phong;
    int samples_per_pixel = 64;  // 1: the pixel centre; more: jittered in a stratified grid
    int max_portal_depth = 256;  // portal crossings per ray
    Precision precision = Precision::Double;
    // true: every sample reads the finest texture level bilinearly, so the pixel's average is a
    // box-filter estimate of the texture under it; false: the renderer's isotropic mip guess.
    bool exact_textures = true;
    // Light's chords in rotating regions (RenderSettings' bounds), tight: a fiftieth of a pixel.
    double chord_pixels = 0.02;
    double chord_turn_deg = 0.5;
    // Called after each finished row with (rows done, rows), never concurrently.
    std::function<void(int, int)> progress;
};

class ReferenceRenderer {
public:
    // Renders the renderer's scene; the renderer must outlive this.
    explicit ReferenceRenderer(const Renderer& renderer) : renderer_(renderer) {}

    Image8 render(const Camera& camera, const ReferenceSettings& settings) const;

private:
    template <typename T>
    Image8 render_in(const Camera& camera, const ReferenceSettings& settings) const;

    const Renderer& renderer_;
};

}  // namespace bolyai
